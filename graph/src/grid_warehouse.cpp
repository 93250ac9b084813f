// The generated warehouse: a geometry derived from the config, then a builder
// that lays out aisles, spurs and the loop in the order the header describes.
#include "agvsim/graph/grid_warehouse.hpp"

#include "grid_builder.hpp"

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
namespace detail {

static int digit_count(long long value) {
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

}  // namespace detail

namespace {

using detail::GridBuilder;
using detail::GridGeometry;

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
  require(c.band_every_rows >= 0 && c.band_door_count >= 0, "band_every_rows and band_door_count must not be negative");
  require(c.band_every_rows == 0 || c.drive_through_bays, "door bands need drive_through_bays");
  require(c.band_lane_gap_m > 0.0, "band_lane_gap_m must be positive");
  require(c.north_door_count == 0 || c.drive_through_bays,
          "north doors need drive_through_bays (the park lanes leave no room for spurs)");
  require(!c.parks_in_rack_area || c.rack_pockets, "parks_in_rack_area needs rack_pockets");
  const GridGeometry geometry{c};
  require(geometry.park_pockets_per_rack() <= c.slots_per_rack,
          "the park spots do not fit beside the narrow aisles (one per slot at most); add racks");
  require(c.door_count <= geometry.door_positions(),
          "door_count " + std::to_string(c.door_count) + " exceeds the " +
              std::to_string(geometry.door_positions()) + " places on the south main aisle");
  require(c.north_door_count <= geometry.north_door_positions(),
          "north_door_count " + std::to_string(c.north_door_count) + " exceeds the " +
              std::to_string(geometry.north_door_positions()) + " places on the north main aisle");
  require(c.band_door_count == 0 || geometry.band_count() > 0, "band_door_count needs a door band");
  require(c.band_door_count <= static_cast<int>(geometry.band_door_places().size()),
          "band_door_count " + std::to_string(c.band_door_count) + " exceeds the " +
              std::to_string(geometry.band_door_places().size()) + " places in a band");
  if (c.drive_through_bays) {
    require(c.repair_count <= geometry.side_facility_places(),
            "the repair bays do not fit along the side aisles; add block_rows");
  } else {
    require(geometry.facility_ys().size() == static_cast<std::size_t>(c.charger_count + c.repair_count),
            "the chargers and repair bays do not fit along the east aisle; add block_rows");
  }
}

}  // namespace

namespace detail {

void GridBuilder::add_racks() {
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
std::vector<NodeIndex> GridBuilder::add_main_aisle(const std::string& prefix, double y_m, bool eastbound) {
  std::vector<NodeIndex> nodes;
  for (int g = 0; g <= geometry.east_g(); ++g) {
    nodes.push_back(node(prefix + padded(g, g_width), NodeKind::waypoint, {geometry.x_m(g), y_m}));
    if (g == 0) continue;
    if (eastbound) join(nodes[nodes.size() - 2], nodes.back(), true);
    else join(nodes.back(), nodes[nodes.size() - 2], true);
  }
  return nodes;
}

void GridBuilder::add_wide_aisles() {
  south = add_main_aisle("south-", geometry.south_y_m(), true);
  north = add_main_aisle("north-", geometry.north_y_m(), false);
  for (int c = 0; c + 1 < config.block_rows; ++c) {
    const std::string prefix = "cross" + std::to_string(c + 1) + "-";
    band_lower.emplace_back();
    band_upper.emplace_back();
    // Alternating directions: each cross aisle is one leg of a smaller loop.
    const bool eastbound = (c % 2 == 0) != config.first_cross_westbound;
    if (geometry.is_band(c)) {
      // Both lanes with a node at every g (the band doors stand at odd g)
      // and running the same way: opposite lanes crossed by the narrow
      // aisles every 5 m would make six-node rings, which six AGVs lock.
      band_lower.back() = add_main_aisle(prefix, geometry.cross_y_m(c), eastbound);
      band_upper.back() = add_main_aisle("band" + std::to_string(c + 1) + "-", geometry.band_upper_y_m(c), eastbound);
      std::vector<NodeIndex> nodes;
      for (std::size_t g = 0; g < band_lower.back().size(); g += 2) nodes.push_back(band_lower.back()[g]);
      cross.push_back(std::move(nodes));
      continue;
    }
    std::vector<NodeIndex> nodes;
    for (int g = 0; g <= geometry.east_g(); g += 2) {
      nodes.push_back(node(prefix + padded(g, g_width), NodeKind::waypoint,
                           {geometry.x_m(g), geometry.cross_y_m(c)}));
      if (g == 0) continue;
      if (eastbound) join(nodes[nodes.size() - 2], nodes.back(), true);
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
void GridBuilder::add_narrow_aisle(int aisle) {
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
    // Park pockets at this slot (parks_in_rack_area): which side, which
    // park. Opposite the halt where one shares the slot.
    std::vector<std::pair<bool, int>> parks_here;
    for (int j = 0; j < geometry.park_pockets_per_rack(); ++j) {
      if (geometry.park_within(j) != within) continue;
      const int index = j * geometry.rack_segments() + block * (config.block_columns + 1) + aisle;
      if (index >= config.park_count) continue;
      bool west = (block + j) % 2 == 0;
      if (halt_face && west == halt_on_west) west = !west;
      parks_here.emplace_back(west, index);
    }
    const auto park_on = [&](bool west) {
      return std::any_of(parks_here.begin(), parks_here.end(), [&](const auto& p) { return p.first == west; });
    };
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
        if (!has_face || halt_face == face || park_on(west)) continue;
        const auto pocket = node(slot_code(face, slot), NodeKind::rack,
                                 {x + (west ? -half_m : half_m), at.y_m});
        join(here, pocket, false);
      }
      for (const auto& [west, index] : parks_here) {
        const auto park = node("PARK" + padded(index + 1, park_width), NodeKind::park,
                               {x + (west ? -half_m : half_m), at.y_m}, {"Park"});
        join(here, park, false);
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
      if (block + 1 < config.block_rows && geometry.is_band(block)) {  // on across the band
        const NodeIndex upper = band_upper[static_cast<std::size_t>(block)][static_cast<std::size_t>(g)];
        join_narrow(aisle, previous, upper);
        previous = upper;
      }
    }
  }
}

// One-way connectors from the north aisle up through every park lane, or
// down, alternately: without them every AGV would enter the park zone at
// its east end and leave it at its west end, and hundreds queue there.
void GridBuilder::add_park_connectors() {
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

}  // namespace detail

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
