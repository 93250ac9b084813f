// The generated warehouse: a geometry derived from the config, then a builder
// that lays out aisles, spurs and the loop in the order the header describes.
#include "agvsim/graph/grid_warehouse.hpp"

#include "grid_geometry.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using detail::GridGeometry;

int digit_count(long long value) {
  int digits = 1;
  while (value >= 10) {
    value /= 10;
    ++digits;
  }
  return digits;
}

// Readable ids keep at least two digits, as the paper's do (A01, south-07).
std::string padded(long long value, int width) {
  std::string digits = std::to_string(value);
  if (static_cast<int>(digits.size()) < width) {
    digits.insert(0, static_cast<std::size_t>(width) - digits.size(), '0');
  }
  return digits;
}

int id_width(long long largest) { return std::max(2, digit_count(largest)); }

// Face 0 = A, 25 = Z, 26 = AA, ... (spreadsheet columns), so any number of
// rack columns keeps letters-then-digits slot codes.
std::string face_code(int face) {
  std::string letters;
  for (int n = face + 1; n > 0; n = (n - 1) / 26) {
    letters.insert(letters.begin(), static_cast<char>('A' + (n - 1) % 26));
  }
  return letters;
}


void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("grid warehouse: " + what);
}

void validate(const GridWarehouseConfig& c) {
  require(c.block_rows >= 1 && c.block_columns >= 1 && c.slots_per_rack >= 1,
          "block_rows, block_columns and slots_per_rack must be at least 1");
  require(c.halts_per_rack >= 0 && c.halts_per_rack <= c.slots_per_rack,
          "halts_per_rack must be between 0 and slots_per_rack");
  require(c.park_count >= 0 && c.door_count >= 0 && c.charger_count >= 0 && c.repair_count >= 0,
          "park, door, charger and repair counts must not be negative");
  for (const double length_m : {c.slot_pitch_m, c.rack_depth_m, c.narrow_aisle_width_m,
                                c.cross_aisle_width_m, c.main_aisle_gap_m, c.door_spur_m,
                                c.park_spur_m, c.facility_spur_m, c.facility_spacing_m}) {
    require(length_m > 0.0, "lengths and spacings must be positive");
  }
  require(c.margin_m >= 0.0, "margin_m must not be negative");
  require(c.park_lane_spacing_m > 2.0 * c.park_spur_m,
          "park_lane_spacing_m must exceed twice park_spur_m (spots of adjacent lanes)");
  require(c.park_connector_spacing >= 0 && c.one_way_aisle_every >= 0,
          "park_connector_spacing and one_way_aisle_every must not be negative");
  require(c.narrow_lanes >= 1 && c.wide_lanes >= 1, "lanes must be at least 1");
  require(c.north_door_count >= 0, "north_door_count must not be negative");
  require(c.north_door_count == 0 || c.drive_through_bays,
          "north doors need drive_through_bays (the park lanes leave no room for spurs)");
  const GridGeometry geometry{c};
  require(c.door_count <= geometry.door_positions(),
          "door_count " + std::to_string(c.door_count) + " exceeds the " +
              std::to_string(geometry.door_positions()) + " places on the south main aisle");
  require(c.north_door_count <= geometry.north_door_positions(),
          "north_door_count " + std::to_string(c.north_door_count) + " exceeds the " +
              std::to_string(geometry.north_door_positions()) + " places on the north main aisle");
  if (c.drive_through_bays) {
    require(c.repair_count <= geometry.side_facility_places(),
            "the repair bays do not fit along the side aisles; add block_rows");
  } else {
    require(geometry.facility_ys().size() == static_cast<std::size_t>(c.charger_count + c.repair_count),
            "the chargers and repair bays do not fit along the east aisle; add block_rows");
  }
}

struct GridBuilder {
  explicit GridBuilder(const GridWarehouseConfig& grid) : config(grid) {}

  const GridWarehouseConfig& config;
  GridGeometry geometry{config};
  Layout layout;
  int g_width = id_width(geometry.east_g());
  int slot_width = id_width(geometry.slots_per_face());
  int aisle_width = id_width(config.block_columns);

  std::vector<NodeIndex> south, north;
  std::vector<std::vector<NodeIndex>> cross;  // [cross][g / 2]
  struct Stop {  // a node of a side aisle's chain, at its height
    double y_m = 0.0;
    NodeIndex junction = kNoNode;
  };
  std::vector<std::vector<NodeIndex>> lanes;  // [lane][g]

  NodeIndex node(std::string id, NodeKind kind, Point at, std::vector<std::string> aliases = {}) {
    return layout.add_node(Node{std::move(id), kind, at, std::move(aliases)});
  }
  // Wide aisles are one-way, driven a -> b; narrow aisles and spurs two-way.
  void join(NodeIndex a, NodeIndex b, bool wide) {
    join(a, b, wide ? config.wide_lanes : config.narrow_lanes, wide);
  }
  void join(NodeIndex a, NodeIndex b, int lane_count, bool one_way) {
    Aisle aisle;
    aisle.from = a;
    aisle.to = b;
    aisle.length_m = distance_m(layout.node(a).position, layout.node(b).position);
    aisle.direction = one_way ? AisleDirection::forward : AisleDirection::both;
    aisle.lanes = lane_count;
    layout.add_aisle(aisle);
  }
  // A step along narrow aisle k, from south to north.
  void join_narrow(int aisle, NodeIndex south_end, NodeIndex north_end) {
    const auto northbound = geometry.one_way_northbound(aisle);
    if (!northbound) join(south_end, north_end, config.narrow_lanes, false);
    else if (*northbound) join(south_end, north_end, config.narrow_lanes, true);
    else join(north_end, south_end, config.narrow_lanes, true);
  }
  std::string slot_code(int face, int slot) const {
    return face_code(face) + padded(slot, slot_width);
  }

  void add_racks() {
    for (int column = 0; column < config.block_columns; ++column) {
      const double x = geometry.x_m(geometry.aisle_g(column)) + config.narrow_aisle_width_m / 2.0;
      for (int block = 0; block < config.block_rows; ++block) {
        layout.add_obstacle(Obstacle{"R" + padded(column + 1, aisle_width) + "-" +
                                         std::to_string(block + 1),
                                     "rack", x, geometry.rack_y_m(block), config.rack_depth_m,
                                     geometry.rack_length_m()});
      }
    }
  }

  // A westbound (or eastbound) chain of nodes at every g, at height y.
  std::vector<NodeIndex> add_main_aisle(const std::string& prefix, double y_m, bool eastbound) {
    std::vector<NodeIndex> nodes;
    for (int g = 0; g <= geometry.east_g(); ++g) {
      nodes.push_back(node(prefix + padded(g, g_width), NodeKind::waypoint, {geometry.x_m(g), y_m}));
      if (g == 0) continue;
      if (eastbound) join(nodes[nodes.size() - 2], nodes.back(), true);
      else join(nodes.back(), nodes[nodes.size() - 2], true);
    }
    return nodes;
  }

  void add_wide_aisles() {
    south = add_main_aisle("south-", geometry.south_y_m(), true);
    north = add_main_aisle("north-", geometry.north_y_m(), false);
    for (int c = 0; c + 1 < config.block_rows; ++c) {
      const std::string prefix = "cross" + std::to_string(c + 1) + "-";
      std::vector<NodeIndex> nodes;
      for (int g = 0; g <= geometry.east_g(); g += 2) {
        nodes.push_back(node(prefix + padded(g, g_width), NodeKind::waypoint,
                             {geometry.x_m(g), geometry.cross_y_m(c)}));
        if (g == 0) continue;
        // Alternating directions: each cross aisle is one leg of a smaller loop.
        if (c % 2 == 0) join(nodes[nodes.size() - 2], nodes.back(), true);
        else join(nodes.back(), nodes[nodes.size() - 2], true);
      }
      cross.push_back(std::move(nodes));
    }
    for (int lane = 0; lane < geometry.lane_count(); ++lane) {
      lanes.push_back(add_main_aisle("lane" + std::to_string(lane + 1) + "-",
                                     geometry.lane_y_m(lane), false));
    }
  }

  // The chain of narrow aisle k from the south main aisle to the north one.
  void add_narrow_aisle(int aisle) {
    const int west_face = 2 * aisle - 1;  // east face of column aisle - 1
    const int east_face = 2 * aisle;      // west face of column aisle
    const bool has_west = aisle > 0;
    const bool has_east = aisle < config.block_columns;
    const int g = geometry.aisle_g(aisle);
    const double x = geometry.x_m(g);
    const double half_m = config.narrow_aisle_width_m / 2.0;

    NodeIndex previous = south[static_cast<std::size_t>(g)];
    for (int slot = 1; slot <= geometry.slots_per_face(); ++slot) {
      const int block = (slot - 1) / config.slots_per_rack;
      const int within = (slot - 1) % config.slots_per_rack + 1;
      // A pocket on a side without a face (west of aisle 0, east of the last
      // aisle) takes the aisle's only face's code, as on the paper's map.
      std::optional<int> halt_face;
      bool halt_on_west = false;
      for (int h = 0; h < config.halts_per_rack; ++h) {
        if (geometry.halt_within(h) != within) continue;
        halt_on_west = (block + h) % 2 == 1;
        if (halt_on_west) halt_face = has_west ? west_face : east_face;
        else halt_face = has_east ? east_face : west_face;
      }
      std::vector<std::string> codes;
      if (has_west && halt_face != west_face) codes.push_back(slot_code(west_face, slot));
      if (has_east && halt_face != east_face) codes.push_back(slot_code(east_face, slot));
      const Point at{x, geometry.slot_y_m(slot)};
      NodeIndex here = 0;
      if (config.rack_pockets) {
        here = node("aisle" + padded(aisle, aisle_width) + "-" + padded(slot, slot_width),
                    NodeKind::waypoint, at);
        for (const bool west : {true, false}) {
          const bool has_face = west ? has_west : has_east;
          const int face = west ? west_face : east_face;
          if (!has_face || halt_face == face) continue;
          const auto pocket = node(slot_code(face, slot), NodeKind::rack,
                                   {x + (west ? -half_m : half_m), at.y_m});
          join(here, pocket, false);
        }
      } else if (codes.empty()) {
        here = node("aisle" + padded(aisle, aisle_width) + "-" + padded(slot, slot_width),
                    NodeKind::waypoint, at);
      } else {
        std::string first = codes.front();
        codes.erase(codes.begin());
        here = node(std::move(first), NodeKind::rack, at, std::move(codes));
      }
      join_narrow(aisle, previous, here);
      if (halt_face) {
        const double side_m = halt_on_west ? -half_m : half_m;
        const auto bay = node(slot_code(*halt_face, slot), NodeKind::halt, {x + side_m, at.y_m});
        join(here, bay, false);
      }
      previous = here;
      if (within == config.slots_per_rack) {
        const NodeIndex next = block + 1 < config.block_rows
                                   ? cross[static_cast<std::size_t>(block)][static_cast<std::size_t>(g / 2)]
                                   : north[static_cast<std::size_t>(g)];
        join_narrow(aisle, previous, next);
        previous = next;
      }
    }
  }

  // One-way connectors from the north aisle up through every park lane, or
  // down, alternately: without them every AGV would enter the park zone at
  // its east end and leave it at its west end, and hundreds queue there.
  void add_park_connectors() {
    if (lanes.empty()) return;
    int connector = 0;
    for (int g = 1; g < geometry.east_g(); ++g) {
      if (!geometry.is_connector_g(g)) continue;
      const auto at = static_cast<std::size_t>(g);
      std::vector<NodeIndex> chain{north[at]};
      for (const auto& lane : lanes) chain.push_back(lane[at]);
      if (connector % 2 == 1) std::reverse(chain.begin(), chain.end());
      for (std::size_t i = 1; i < chain.size(); ++i) join(chain[i - 1], chain[i], true);
      ++connector;
    }
  }

  // West aisle, southbound: top park lane -> ... -> north aisle -> cross
  // aisles -> south aisle, through the g = 0 node of each.
  void add_west_strip() {
    std::vector<Stop> stops;
    for (const auto& lane : lanes) stops.push_back({layout.node(lane.front()).position.y_m, lane.front()});
    stops.push_back({geometry.north_y_m(), north.front()});
    for (const auto& c : cross) stops.push_back({layout.node(c.front()).position.y_m, c.front()});
    if (config.drive_through_bays) add_drive_through_facilities(false, stops);
    // Southbound: from the top down to the south aisle.
    std::stable_sort(stops.begin(), stops.end(), [](const Stop& a, const Stop& b) { return a.y_m > b.y_m; });
    NodeIndex previous = kNoNode;
    for (const auto& stop : stops) {
      if (previous != kNoNode) join(previous, stop.junction, true);
      previous = stop.junction;
    }
    join(previous, south.front(), true);
  }

  // The chargers that fit then the repair bays, alternately east and west
  // from the south, each between two junctions of its side aisle: entered from the
  // upstream one, left to the downstream one (east: northbound, west:
  // southbound). Junctions join `stops`, the side aisle's chain.
  void add_drive_through_facilities(bool east, std::vector<Stop>& stops) {
    const auto slots = geometry.facility_slot_ys();
    const int chargers = geometry.side_charger_count();
    const int total = chargers + config.repair_count;
    const double side_x = geometry.x_m(east ? geometry.east_g() : 0);
    const double facility_x = side_x + (east ? config.facility_spur_m : -config.facility_spur_m);
    const std::string side = east ? "east-j" : "west-j";
    const int width = id_width(2 * static_cast<long long>(slots.size()));
    std::vector<NodeIndex> junctions(slots.size() + 1, kNoNode);  // [k]: slot k's lower end, [k + 1] its upper
    int named = 0;
    const auto junction = [&](std::size_t k, double y_m) {
      if (junctions[k] == kNoNode) {
        junctions[k] = node(side + padded(++named, width), NodeKind::waypoint, {side_x, y_m});
        stops.push_back({y_m, junctions[k]});
      }
      return junctions[k];
    };
    for (int f = east ? 0 : 1; f < total; f += 2) {
      const auto k = static_cast<std::size_t>(f / 2);
      assert(k < slots.size() && "validate() checked that the facilities fit");
      const bool charger = f < chargers;
      const std::string number = std::to_string(charger ? f + 1 : f + 1 - chargers);
      const Point at{facility_x, slots[k] + config.facility_spacing_m / 2.0};
      const auto facility = charger ? node("CHG" + number, NodeKind::charger, at, {"Charger"})
                                    : node("REP" + number, NodeKind::repair, at, {"Repair"});
      // Consecutive slots share a junction only when they are one spacing apart.
      const bool adjacent = k > 0 && std::abs(slots[k] - slots[k - 1] - config.facility_spacing_m) < 1e-9;
      if (!adjacent && k > 0 && junctions[k] != kNoNode) junctions[k] = kNoNode;
      const auto lower = junction(k, slots[k]);
      const auto upper = junction(k + 1, slots[k] + config.facility_spacing_m);
      join(east ? lower : upper, facility, config.narrow_lanes, true);
      join(facility, east ? upper : lower, config.narrow_lanes, true);
    }
  }

  // East aisle, northbound from the south aisle to the top park lane, through
  // the crossings and the charger and repair junctions, in order of y.
  void add_east_strip() {
    std::vector<Stop> stops;
    const auto east = static_cast<std::size_t>(geometry.east_g());
    for (const auto& c : cross) stops.push_back({layout.node(c.back()).position.y_m, c.back()});
    stops.push_back({geometry.north_y_m(), north[east]});
    for (const auto& lane : lanes) stops.push_back({layout.node(lane[east]).position.y_m, lane[east]});

    if (config.drive_through_bays) add_drive_through_facilities(true, stops);
    const auto ys = config.drive_through_bays ? std::vector<double>{} : geometry.facility_ys();
    assert((config.drive_through_bays ||
            ys.size() == static_cast<std::size_t>(config.charger_count + config.repair_count)) &&
           "validate() checked that the facilities fit");
    const double x = geometry.x_m(geometry.east_g());
    const double facility_x = x + config.facility_spur_m;
    for (std::size_t f = 0; f < ys.size(); ++f) {
      const bool charger = f < static_cast<std::size_t>(config.charger_count);
      const std::size_t number = charger ? f + 1 : f + 1 - static_cast<std::size_t>(config.charger_count);
      const std::string suffix = std::to_string(number);
      const auto junction = node((charger ? "east-charger" : "east-repair") + suffix,
                                 NodeKind::waypoint, {x, ys[f]});
      const auto facility = charger
          ? node("CHG" + suffix, NodeKind::charger, {facility_x, ys[f]}, {"Charger"})
          : node("REP" + suffix, NodeKind::repair, {facility_x, ys[f]}, {"Repair"});
      join(junction, facility, false);
      stops.push_back({ys[f], junction});
    }
    std::stable_sort(stops.begin(), stops.end(),
                     [](const Stop& a, const Stop& b) { return a.y_m < b.y_m; });
    NodeIndex previous = south[east];
    for (const auto& stop : stops) {
      join(previous, stop.junction, true);
      previous = stop.junction;
    }
  }

  // A drive-through door around centre g: in from its main aisle's node
  // upstream of g through a queue node (the next AGV for the door waits
  // there, off the aisle), out to the node downstream, so an AGV leaving
  // never meets one coming in. South aisle eastbound, north westbound.
  void add_door_loop(int number, int g, bool north_side) {
    const auto& aisle = north_side ? north : south;
    const int upstream = north_side ? g + 1 : g - 1;
    const int downstream = north_side ? g - 1 : g + 1;
    const double y_m = north_side ? geometry.north_door_y_m() : geometry.south_y_m() - config.door_spur_m;
    const std::string name = std::to_string(number);
    const auto queue = node("door" + name + "-queue", NodeKind::waypoint, {geometry.x_m(upstream), y_m});
    const auto door = node("DOOR" + name, NodeKind::door, {geometry.x_m(downstream), y_m}, {"Door"});
    join(aisle[static_cast<std::size_t>(upstream)], queue, config.narrow_lanes, true);
    join(queue, door, config.narrow_lanes, true);
    join(door, aisle[static_cast<std::size_t>(downstream)], config.narrow_lanes, true);
  }

  // The chargers beyond the side aisles' places, on the charger lanes above
  // the park lanes: each in from lane node g and out to g - 1 (westbound),
  // north and south of the lane.
  void add_lane_chargers() {
    const int first = geometry.side_charger_count();
    const auto gs = geometry.charger_lane_gs();
    const double half_step_m = geometry.step_m() / 2.0;
    for (int c = first; c < config.charger_count; ++c) {
      const int within = (c - first) % geometry.chargers_per_lane();
      const int lane = geometry.park_lane_count() + (c - first) / geometry.chargers_per_lane();
      const int g = gs[static_cast<std::size_t>(within / 2)];
      const double side_m = within % 2 == 0 ? config.park_spur_m : -config.park_spur_m;
      const auto& chain = lanes[static_cast<std::size_t>(lane)];
      const auto charger = node("CHG" + std::to_string(c + 1), NodeKind::charger,
                                {geometry.x_m(g) - half_step_m, geometry.lane_y_m(lane) + side_m}, {"Charger"});
      join(chain[static_cast<std::size_t>(g)], charger, config.narrow_lanes, true);
      join(charger, chain[static_cast<std::size_t>(g - 1)], config.narrow_lanes, true);
    }
  }

  void add_doors_and_parks() {
    for (int d = 0; d < config.door_count; ++d) {
      const int g = geometry.door_g(d, config.door_count, false);
      if (config.drive_through_bays) {
        add_door_loop(d + 1, g, false);
        continue;
      }
      const auto door = node("DOOR" + std::to_string(d + 1), NodeKind::door,
                             {geometry.x_m(g), geometry.south_y_m() - config.door_spur_m}, {"Door"});
      join(south[static_cast<std::size_t>(g)], door, false);
    }
    for (int d = 0; d < config.north_door_count; ++d) {
      add_door_loop(config.door_count + d + 1, geometry.door_g(d, config.north_door_count, true), true);
    }
    const int park_width = id_width(config.park_count);
    const auto park_gs = geometry.park_gs();
    for (int p = 0; p < config.park_count; ++p) {
      const int lane = p / geometry.parks_per_lane();
      const int within = p % geometry.parks_per_lane();
      const int g = park_gs[static_cast<std::size_t>(within / 2)];
      const double side_m = within % 2 == 0 ? -config.park_spur_m : config.park_spur_m;
      const auto park = node("PARK" + padded(p + 1, park_width), NodeKind::park,
                             {geometry.x_m(g), geometry.lane_y_m(lane) + side_m}, {"Park"});
      join(lanes[static_cast<std::size_t>(lane)][static_cast<std::size_t>(g)], park, false);
    }
  }
};

}  // namespace

Layout make_grid_warehouse(const GridWarehouseConfig& config) {
  validate(config);
  GridBuilder builder(config);
  builder.layout.set_outline({builder.geometry.width_m(), builder.geometry.height_m()});
  builder.add_racks();
  builder.add_wide_aisles();
  for (int aisle = 0; aisle <= config.block_columns; ++aisle) builder.add_narrow_aisle(aisle);
  builder.add_park_connectors();
  builder.add_west_strip();
  builder.add_east_strip();
  builder.add_doors_and_parks();
  if (config.drive_through_bays) builder.add_lane_chargers();
  return std::move(builder.layout);
}

}  // namespace agvsim
