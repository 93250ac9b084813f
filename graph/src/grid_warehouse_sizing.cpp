// Sizing a generated warehouse for a fleet (grid_warehouse_for_fleet) and
// the node count it aims at.
#include "agvsim/graph/grid_warehouse.hpp"

#include "grid_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace agvsim {

using detail::GridGeometry;

std::size_t grid_rack_area_aisle_nodes(const GridWarehouseConfig& config) {
  const GridGeometry geometry{config};
  const auto narrow = static_cast<std::size_t>((config.block_columns + 1) * geometry.slots_per_face());
  // A door band's two lanes have a node at every g, a cross aisle at every other.
  const int bands = geometry.band_count();
  const auto cross = static_cast<std::size_t>((config.block_rows - 1 - bands) * (geometry.east_g() / 2 + 1) +
                                              bands * 2 * (geometry.east_g() + 1));
  const auto main = static_cast<std::size_t>(2 * (geometry.east_g() + 1));
  return narrow + cross + main;
}

namespace {

// Enough rows to make any fleet up to the CLI's limit square; the search stops long before.
constexpr int kMostBlockRows = 1000;

int at_least_one(double count) { return std::max(1, static_cast<int>(std::ceil(count))); }

// The fewest columns that give `target_nodes` rack-area aisle nodes with the
// candidate's rows; the count grows linearly in the columns.
// With rack pockets the pockets count too: an AGV at a rack stands in one.
// Halt bays are not counted (the paper's 434 are rack slots and waypoints),
// nor park pockets, which the caller adds to its target: each may take a
// rack slot's place.
std::size_t counted_nodes(const GridWarehouseConfig& config) {
  if (!config.rack_pockets) return grid_rack_area_aisle_nodes(config);
  const int faces = 2 * config.block_columns * config.block_rows * config.slots_per_rack;
  const int halts = config.block_rows * (config.block_columns + 1) * config.halts_per_rack;
  return grid_rack_area_aisle_nodes(config) + static_cast<std::size_t>(std::max(0, faces - halts));
}

int columns_for(GridWarehouseConfig candidate, std::size_t target_nodes) {
  candidate.block_columns = 2;
  const auto two = counted_nodes(candidate);
  candidate.block_columns = 1;
  const auto one = counted_nodes(candidate);
  const auto per_column = two - one;
  if (target_nodes <= one) return 1;
  return 1 + static_cast<int>((target_nodes - one + per_column - 1) / per_column);
}

// The generator before issue 19: the door count in the paper's proportion,
// capped at one every other south-aisle node.
GridWarehouseConfig compact_for_fleet(double fleet, GridWarehouseConfig config, const FleetSizing& sizing,
                                      std::size_t target_nodes) {
  const int doors_wanted = at_least_one(fleet / sizing.agvs_per_door);

  // Try every number of block rows; for each, the fewest columns that give
  // the target node count. Keep the one nearest the preferred aspect among
  // those where the doors and facilities fit; taller ones only get narrower.
  std::optional<GridWarehouseConfig> best;
  double best_score = std::numeric_limits<double>::infinity();
  for (int rows = 1;; ++rows) {
    GridWarehouseConfig candidate = config;
    candidate.block_rows = rows;
    candidate.block_columns = columns_for(candidate, target_nodes);
    const GridGeometry geometry{candidate};
    candidate.door_count = std::min(doors_wanted, geometry.east_g() / 2);
    const bool fits = geometry.facility_ys().size() ==
                      static_cast<std::size_t>(candidate.charger_count + candidate.repair_count);
    if (fits) {
      const double score =
          std::abs(std::log(geometry.width_m() / geometry.height_m() / sizing.width_per_height));
      if (score < best_score) {
        best_score = score;
        best = candidate;
      } else {
        break;  // the aspect only moves further away from here on
      }
    }
    if (candidate.block_columns == 1 && best) break;
  }
  return *best;
}

// Drive-through style: doors for the sized rate on both main aisles, enough
// narrow aisles for the rack visits, facilities on both side aisles; of the
// shapes that hold all that, the one nearest the preferred aspect.
GridWarehouseConfig drive_through_for_fleet(double fleet, GridWarehouseConfig config,
                                            const FleetSizing& sizing, std::size_t target_nodes) {
  config.drive_through_bays = true;
  config.rack_pockets = true;
  config.parks_in_rack_area = true;
  target_nodes += static_cast<std::size_t>(config.park_count);  // the park pockets take rack slots' places
  const double rate = fleet * sizing.orders_per_agv_hour;
  // One door on each main aisle at least, so both halves of the loop serve.
  const int doors = std::max(2, at_least_one(rate * sizing.door_visits_per_order / sizing.door_visits_per_hour));
  const int aisles = at_least_one(rate * sizing.rack_visits_per_order / sizing.aisle_visits_per_hour);
  config.band_every_rows = sizing.rows_per_band;
  config.first_cross_westbound = true;

  // Shapes within max_aspect first; the nearest to it only if none is.
  std::optional<GridWarehouseConfig> best, nearest;
  double best_score = std::numeric_limits<double>::infinity();
  double nearest_aspect = std::numeric_limits<double>::infinity();
  for (int rows = 1; rows <= kMostBlockRows; ++rows) {
    GridWarehouseConfig candidate = config;
    candidate.block_rows = rows;
    candidate.block_columns = std::max(aisles - 1, columns_for(candidate, target_nodes));
    // The doors shared evenly between the door lines (the main aisles and
    // the bands), the main aisles taking what does not divide.
    const int bands = GridGeometry{candidate}.band_count();
    candidate.band_door_count = bands > 0 ? doors / (2 + bands) : 0;
    const int perimeter = doors - bands * candidate.band_door_count;
    candidate.door_count = (perimeter + 1) / 2;
    candidate.north_door_count = perimeter / 2;
    // Widen until both main aisles hold their doors.
    for (;;) {
      const GridGeometry geometry{candidate};
      if (geometry.door_positions() >= candidate.door_count &&
          geometry.north_door_positions() >= candidate.north_door_count) {
        break;
      }
      ++candidate.block_columns;
    }
    const GridGeometry geometry{candidate};
    if (geometry.side_facility_places() < candidate.repair_count) continue;
    if (geometry.aspect() < nearest_aspect) {
      nearest_aspect = geometry.aspect();
      nearest = candidate;
    }
    if (geometry.aspect() > sizing.max_aspect) {
      if (geometry.height_m() > geometry.width_m()) break;  // taller from here on
      continue;
    }
    const double score = std::abs(std::log(geometry.width_m() / geometry.height_m() / sizing.width_per_height));
    if (score >= best_score) break;  // taller from here on: the aspect only moves away
    best_score = score;
    best = candidate;
  }
  if (!best) best = nearest;
  if (!best) throw std::invalid_argument("grid_warehouse_for_fleet: no shape holds the facilities");
  return *best;
}

}  // namespace

FleetSizing compact_fleet_sizing() {
  FleetSizing sizing;
  sizing.style = GridStyle::compact;
  return sizing;
}

GridWarehouseConfig grid_warehouse_for_fleet(std::size_t agvs, const FleetSizing& sizing) {
  if (agvs == 0) throw std::invalid_argument("grid_warehouse_for_fleet: the fleet is empty");
  if (!(sizing.agvs_per_aisle_node > 0.0 && sizing.park_spots_per_agv >= 1.0 &&
        sizing.agvs_per_charger > 0.0 && sizing.agvs_per_door > 0.0 &&
        sizing.agvs_per_repair > 0.0 && sizing.width_per_height > 0.0 && sizing.max_aspect >= 1.0 &&
        sizing.orders_per_agv_hour > 0.0 && sizing.door_visits_per_order > 0.0 &&
        sizing.rack_visits_per_order > 0.0 && sizing.door_visits_per_hour > 0.0 &&
        sizing.aisle_visits_per_hour > 0.0 && sizing.fleet_doubling_nodes >= 0.0 && sizing.rows_per_band >= 0)) {
    throw std::invalid_argument(
        "grid_warehouse_for_fleet: ratios must be positive, park_spots_per_agv and max_aspect at least 1");
  }
  const auto fleet = static_cast<double>(agvs);
  GridWarehouseConfig config;
  config.one_way_aisle_every = sizing.one_way_aisle_every;
  config.park_count = at_least_one(fleet * sizing.park_spots_per_agv);
  config.charger_count = at_least_one(fleet / sizing.agvs_per_charger);
  config.repair_count = at_least_one(fleet / sizing.agvs_per_repair);
  if (sizing.style == GridStyle::compact) {
    const auto target_nodes = static_cast<std::size_t>(std::ceil(fleet / sizing.agvs_per_aisle_node));
    return compact_for_fleet(fleet, config, sizing, target_nodes);
  }
  const double spread = sizing.fleet_doubling_nodes > 0.0 ? 1.0 + fleet / sizing.fleet_doubling_nodes : 1.0;
  const auto target_nodes = static_cast<std::size_t>(std::ceil(fleet * spread / sizing.agvs_per_aisle_node));
  return drive_through_for_fleet(fleet, config, sizing, target_nodes);
}

GridCapacity grid_warehouse_capacity(const GridWarehouseConfig& config, const FleetSizing& sizing) {
  GridCapacity capacity;
  capacity.doors = config.door_count + config.north_door_count + GridGeometry{config}.band_count() * config.band_door_count;
  capacity.narrow_aisles = config.block_columns + 1;
  capacity.door_orders_per_hour = capacity.doors * sizing.door_visits_per_hour / sizing.door_visits_per_order;
  capacity.rack_orders_per_hour = capacity.narrow_aisles * sizing.aisle_visits_per_hour / sizing.rack_visits_per_order;
  return capacity;
}

}  // namespace agvsim
