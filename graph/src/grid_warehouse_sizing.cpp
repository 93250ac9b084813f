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
  const auto cross = static_cast<std::size_t>((config.block_rows - 1) * (geometry.east_g() / 2 + 1));
  const auto main = static_cast<std::size_t>(2 * (geometry.east_g() + 1));
  return narrow + cross + main;
}

GridWarehouseConfig grid_warehouse_for_fleet(std::size_t agvs, const FleetSizing& sizing) {
  if (agvs == 0) throw std::invalid_argument("grid_warehouse_for_fleet: the fleet is empty");
  if (!(sizing.agvs_per_aisle_node > 0.0 && sizing.park_spots_per_agv >= 1.0 &&
        sizing.agvs_per_charger > 0.0 && sizing.agvs_per_door > 0.0 &&
        sizing.agvs_per_repair > 0.0 && sizing.width_per_height > 0.0)) {
    throw std::invalid_argument(
        "grid_warehouse_for_fleet: ratios must be positive, park_spots_per_agv at least 1");
  }
  const auto fleet = static_cast<double>(agvs);
  const auto at_least_one = [](double count) { return std::max(1, static_cast<int>(std::ceil(count))); };
  GridWarehouseConfig config;
  config.one_way_aisle_every = sizing.one_way_aisle_every;
  config.park_count = at_least_one(fleet * sizing.park_spots_per_agv);
  config.charger_count = at_least_one(fleet / sizing.agvs_per_charger);
  config.repair_count = at_least_one(fleet / sizing.agvs_per_repair);
  const int doors_wanted = at_least_one(fleet / sizing.agvs_per_door);
  const auto target_nodes = static_cast<std::size_t>(std::ceil(fleet / sizing.agvs_per_aisle_node));

  // Try every number of block rows; for each, the fewest columns that give
  // the target node count. Keep the one nearest the preferred aspect among
  // those where the doors and facilities fit; taller ones only get narrower.
  std::optional<GridWarehouseConfig> best;
  double best_score = std::numeric_limits<double>::infinity();
  for (int rows = 1;; ++rows) {
    GridWarehouseConfig candidate = config;
    candidate.block_rows = rows;
    candidate.block_columns = 1;
    // The node count grows linearly in the columns: count(1) + (columns - 1) * per_column.
    candidate.block_columns = 2;
    const auto two = grid_rack_area_aisle_nodes(candidate);
    candidate.block_columns = 1;
    const auto one = grid_rack_area_aisle_nodes(candidate);
    const auto per_column = two - one;
    if (target_nodes > one) {
      candidate.block_columns = 1 + static_cast<int>((target_nodes - one + per_column - 1) / per_column);
    }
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

}  // namespace agvsim
