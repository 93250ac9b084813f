// Where the generated warehouse puts everything (grid_warehouse.hpp): shared
// by the builder and the fleet sizing, which needs the geometry without
// building the layout. Internal to the graph library.
#pragma once

#include "agvsim/graph/grid_warehouse.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace agvsim::detail {

// Where everything goes. Grid index g numbers the main-aisle nodes from the
// west aisle (g = 0) to the east aisle (g = east_g()), half an aisle spacing
// apart; narrow aisle k sits at g = 2k + 2.
struct GridGeometry {
  const GridWarehouseConfig& config;

  int east_g() const { return 2 * config.block_columns + 4; }
  int aisle_g(int aisle) const { return 2 * aisle + 2; }
  double step_m() const { return (config.narrow_aisle_width_m + config.rack_depth_m) / 2.0; }
  double x_m(int g) const { return config.margin_m + g * step_m(); }
  double rack_length_m() const { return config.slots_per_rack * config.slot_pitch_m; }
  int slots_per_face() const { return config.block_rows * config.slots_per_rack; }

  double south_y_m() const { return config.margin_m + config.door_spur_m; }
  double rack_y_m(int block) const {
    return south_y_m() + config.main_aisle_gap_m +
           block * (rack_length_m() + config.cross_aisle_width_m);
  }
  double slot_y_m(int slot) const {  // 1-based from the south
    const int block = (slot - 1) / config.slots_per_rack;
    const int within = (slot - 1) % config.slots_per_rack;
    return rack_y_m(block) + (within + 0.5) * config.slot_pitch_m;
  }
  double cross_y_m(int cross) const {
    return rack_y_m(cross) + rack_length_m() + config.cross_aisle_width_m / 2.0;
  }
  double north_y_m() const {
    return rack_y_m(config.block_rows - 1) + rack_length_m() + config.main_aisle_gap_m;
  }

  // North-south connectors through the park zone, every park_connector_spacing
  // nodes strictly between the strips.
  bool is_connector_g(int g) const {
    return config.park_connector_spacing > 0 && g > 0 && g < east_g() &&
           g % config.park_connector_spacing == 0;
  }
  // Park spots sit beside the lane nodes strictly between the two strips,
  // except where a connector passes.
  std::vector<int> park_gs() const {
    std::vector<int> gs;
    for (int g = 1; g < east_g(); ++g) {
      if (!is_connector_g(g)) gs.push_back(g);
    }
    return gs;
  }
  int parks_per_lane() const { return 2 * static_cast<int>(park_gs().size()); }
  int lane_count() const { return (config.park_count + parks_per_lane() - 1) / parks_per_lane(); }
  double lane_y_m(int lane) const { return north_y_m() + (lane + 1) * config.park_lane_spacing_m; }
  double strip_top_y_m() const {
    return lane_count() > 0 ? lane_y_m(lane_count() - 1) : north_y_m();
  }

  // Door d at one of the g = 1 .. east_g() - 1 positions, spread evenly.
  int door_positions() const { return east_g() - 1; }
  int door_g(int door) const {
    return 1 + (2 * door + 1) * door_positions() / (2 * config.door_count);
  }

  // Empty for a two-way narrow aisle; else whether this one-way aisle runs north.
  std::optional<bool> one_way_northbound(int aisle) const {
    const int every = config.one_way_aisle_every;
    if (every <= 0 || (aisle + 1) % every != 0) return std::nullopt;
    return ((aisle + 1) / every) % 2 == 1;
  }

  // Within-rack slot (1-based) of halt h; spread evenly along the rack.
  int halt_within(int halt) const {
    return (2 * halt + 1) * config.slots_per_rack / (2 * config.halts_per_rack) + 1;
  }

  // Junction ys for the chargers then the repair bays on the east aisle, from
  // the south end of the racks northward; a spot closer than half a spacing
  // to a crossing aisle is skipped so junctions never crowd each other.
  // Fewer than asked when the east aisle is too short.
  std::vector<double> facility_ys() const {
    std::vector<double> crossings;
    for (int c = 0; c + 1 < config.block_rows; ++c) crossings.push_back(cross_y_m(c));
    crossings.push_back(north_y_m());
    for (int lane = 0; lane < lane_count(); ++lane) crossings.push_back(lane_y_m(lane));
    const auto wanted = static_cast<std::size_t>(config.charger_count + config.repair_count);
    const double clearance_m = config.facility_spacing_m / 2.0;
    std::vector<double> ys;
    for (double y = rack_y_m(0); ys.size() < wanted && y < strip_top_y_m() - clearance_m;
         y += config.facility_spacing_m) {
      const bool crowded = std::any_of(crossings.begin(), crossings.end(), [&](double c) {
        return std::abs(c - y) < clearance_m;
      });
      if (!crowded) ys.push_back(y);
    }
    return ys;
  }

  double width_m() const { return x_m(east_g()) + config.facility_spur_m + config.margin_m; }
  double height_m() const {
    return strip_top_y_m() + (lane_count() > 0 ? config.park_spur_m : 0.0) + config.margin_m;
  }
};

}  // namespace agvsim::detail
