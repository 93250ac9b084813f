// The generated warehouse's side aisles, doors, chargers, repair bays and
// park spots (the builder is in grid_builder.hpp).
#include "grid_builder.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace agvsim::detail {

// West aisle, southbound: top park lane -> ... -> north aisle -> cross
// aisles -> south aisle, through the g = 0 node of each.
void GridBuilder::add_west_strip() {
  std::vector<Stop> stops;
  for (const auto& lane : lanes) stops.push_back({layout.node(lane.front()).position.y_m, lane.front()});
  stops.push_back({geometry.north_y_m(), north.front()});
  for (const auto& c : cross) stops.push_back({layout.node(c.front()).position.y_m, c.front()});
  for (const auto& b : band_upper) {
    if (!b.empty()) stops.push_back({layout.node(b.front()).position.y_m, b.front()});
  }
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
void GridBuilder::add_drive_through_facilities(bool east, std::vector<Stop>& stops) {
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
void GridBuilder::add_east_strip() {
  std::vector<Stop> stops;
  const auto east = static_cast<std::size_t>(geometry.east_g());
  for (const auto& c : cross) stops.push_back({layout.node(c.back()).position.y_m, c.back()});
  for (const auto& b : band_upper) {
    if (!b.empty()) stops.push_back({layout.node(b.back()).position.y_m, b.back()});
  }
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
void GridBuilder::add_door_loop(int number, int g, bool north_side) {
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

// A band door at g between the band's lanes: in from one lane through the
// queue node, out to the other (northbound: lower to upper).
void GridBuilder::add_band_door(int number, int cross_index, int g, bool northbound) {
  const auto at = static_cast<std::size_t>(g);
  const auto c = static_cast<std::size_t>(cross_index);
  const NodeIndex from = northbound ? band_lower[c][at] : band_upper[c][at];
  const NodeIndex to = northbound ? band_upper[c][at] : band_lower[c][at];
  const double lower_y_m = geometry.cross_y_m(cross_index);
  const double third_m = config.band_lane_gap_m / 3.0;
  const std::string name = std::to_string(number);
  const double x = geometry.x_m(g);
  const auto queue = node("door" + name + "-queue", NodeKind::waypoint,
                          {x, northbound ? lower_y_m + third_m : lower_y_m + 2.0 * third_m});
  const auto door = node("DOOR" + name, NodeKind::door,
                         {x, northbound ? lower_y_m + 2.0 * third_m : lower_y_m + third_m}, {"Door"});
  join(from, queue, config.narrow_lanes, true);
  join(queue, door, config.narrow_lanes, true);
  join(door, to, config.narrow_lanes, true);
}

// The chargers beyond the side aisles' places, on the charger lanes above
// the park lanes: each in from lane node g and out to g - 1 (westbound),
// north and south of the lane.
void GridBuilder::add_lane_chargers() {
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

void GridBuilder::add_doors_and_parks() {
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
  int number = config.door_count + config.north_door_count;
  for (int c = 0; c + 1 < config.block_rows; ++c) {
    if (!geometry.is_band(c)) continue;
    for (int d = 0; d < config.band_door_count; ++d) {
      add_band_door(++number, c, GridGeometry::spread(geometry.band_door_places(), d, config.band_door_count), d % 2 == 0);
    }
  }
  if (config.parks_in_rack_area) return;  // the narrow aisles have them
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

}  // namespace agvsim::detail
