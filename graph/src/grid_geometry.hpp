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
  // Drive-through facilities also line the west aisle, west of it.
  double west_facility_m() const { return config.drive_through_bays ? config.facility_spur_m : 0.0; }
  double x_m(int g) const { return config.margin_m + west_facility_m() + g * step_m(); }
  double rack_length_m() const { return config.slots_per_rack * config.slot_pitch_m; }
  int slots_per_face() const { return config.block_rows * config.slots_per_rack; }

  double south_y_m() const { return config.margin_m + config.door_spur_m; }
  // Door bands: cross aisle c is a band's lower lane; the bands below a
  // block push it north by their lane gap.
  // One band per band_every_rows block rows (the first after as many),
  // spread evenly so that no section of racks is much thinner than another.
  int band_count() const { return config.band_every_rows > 0 ? (config.block_rows - 1) / config.band_every_rows : 0; }
  bool is_band(int cross) const {
    const int bands = band_count();
    for (int k = 1; k <= bands; ++k) {
      if (k * config.block_rows / (bands + 1) == cross + 1) return true;
    }
    return false;
  }
  int bands_below(int block) const {
    int bands = 0;
    for (int c = 0; c < block; ++c) bands += is_band(c) ? 1 : 0;
    return bands;
  }
  double band_upper_y_m(int cross) const { return cross_y_m(cross) + config.band_lane_gap_m; }
  // Band doors stand between the narrow aisles (odd g), spread evenly.
  std::vector<int> band_door_places() const {
    std::vector<int> gs;
    for (int g = 1; g < east_g(); g += 2) gs.push_back(g);
    return gs;
  }
  double rack_y_m(int block) const {
    return south_y_m() + config.main_aisle_gap_m +
           block * (rack_length_m() + config.cross_aisle_width_m) + bands_below(block) * config.band_lane_gap_m;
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
  int park_lane_count() const {
    if (config.parks_in_rack_area) return 0;
    return (config.park_count + parks_per_lane() - 1) / parks_per_lane();
  }
  // Parks in the rack area: rack segments (one narrow aisle beside one rack
  // block), park pockets per segment, and where park j of a segment sits.
  int rack_segments() const { return config.block_rows * (config.block_columns + 1); }
  int park_pockets_per_rack() const {
    if (!config.parks_in_rack_area || config.park_count == 0) return 0;
    return (config.park_count + rack_segments() - 1) / rack_segments();
  }
  int park_within(int park) const {
    return (2 * park + 1) * config.slots_per_rack / (2 * park_pockets_per_rack()) + 1;
  }

  // Drive-through: the chargers that do not fit on the side aisles (after
  // the repair bays) line charger lanes above the park lanes, one on each
  // side of every lane step from g to g - 1 (g even, no connector at either).
  int side_facility_places() const {
    return config.drive_through_bays ? 2 * static_cast<int>(facility_slot_ys().size()) : 0;
  }
  int side_charger_count() const {
    if (!config.drive_through_bays) return config.charger_count;
    return std::clamp(side_facility_places() - config.repair_count, 0, config.charger_count);
  }
  std::vector<int> charger_lane_gs() const {
    std::vector<int> gs;
    for (int g = 2; g < east_g(); g += 2) {
      if (!is_connector_g(g) && !is_connector_g(g - 1)) gs.push_back(g);
    }
    return gs;
  }
  int chargers_per_lane() const { return 2 * static_cast<int>(charger_lane_gs().size()); }
  int charger_lane_count() const {
    const int left = config.charger_count - side_charger_count();
    return left > 0 ? (left + chargers_per_lane() - 1) / chargers_per_lane() : 0;
  }
  int lane_count() const { return park_lane_count() + charger_lane_count(); }
  // The north doors' row lies between the north aisle and the park lanes.
  double north_door_y_m() const { return north_y_m() + config.door_spur_m; }
  double park_zone_y_m() const {
    return config.drive_through_bays && config.north_door_count > 0 ? north_door_y_m() : north_y_m();
  }
  double lane_y_m(int lane) const { return park_zone_y_m() + (lane + 1) * config.park_lane_spacing_m; }
  double strip_top_y_m() const {
    return lane_count() > 0 ? lane_y_m(lane_count() - 1) : park_zone_y_m();
  }

  // Where doors may go along a main aisle, as grid indices. Spurs: any g
  // strictly between the strips. Drive-through: the centres of the door
  // loops, g = 2, 5, 8, ... (each loop spans g - 1 .. g + 1, the next one
  // starts a step further); on the north aisle none next to a park
  // connector, whose arc would cross the loop.
  std::vector<int> door_places(bool north) const {
    std::vector<int> gs;
    if (!config.drive_through_bays) {
      for (int g = 1; g < east_g(); ++g) gs.push_back(g);
      return gs;
    }
    for (int g = 2; g + 2 <= east_g(); g += 3) {
      const bool crossed = north && (is_connector_g(g - 1) || is_connector_g(g) || is_connector_g(g + 1));
      if (!crossed) gs.push_back(g);
    }
    return gs;
  }
  int door_positions() const { return static_cast<int>(door_places(false).size()); }
  int north_door_positions() const { return static_cast<int>(door_places(true).size()); }
  // Door d of `count` at one of the places, spread evenly.
  int door_g(int door, int count, bool north) const {
    return spread(door_places(north), door, count);
  }
  static int spread(const std::vector<int>& places, int door, int count) {
    const auto n = static_cast<int>(places.size());
    return places[static_cast<std::size_t>((2 * door + 1) * n / (2 * count))];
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

  // Side-aisle crossings: cross aisles and the north aisle, then the lanes.
  std::vector<double> rack_crossing_ys() const {
    std::vector<double> crossings;
    for (int c = 0; c + 1 < config.block_rows; ++c) {
      crossings.push_back(cross_y_m(c));
      if (is_band(c)) crossings.push_back(band_upper_y_m(c));
    }
    crossings.push_back(north_y_m());
    return crossings;
  }
  std::vector<double> side_crossing_ys() const {
    auto crossings = rack_crossing_ys();
    for (int lane = 0; lane < lane_count(); ++lane) crossings.push_back(lane_y_m(lane));
    return crossings;
  }

  // Drive-through facilities: the lower junction y of every place along a
  // side aisle beside the rack area (the same on the east and the west
  // one; not beside the park zone, whose size depends on them). A facility is
  // entered from one junction and left to the next, facility_spacing_m
  // apart, both at least half a spacing from any crossing; consecutive
  // facilities share a junction.
  std::vector<double> facility_slot_ys() const {
    const auto crossings = rack_crossing_ys();
    const double clearance_m = config.facility_spacing_m / 2.0;
    const auto clear = [&](double y) {
      return std::none_of(crossings.begin(), crossings.end(),
                          [&](double c) { return std::abs(c - y) < clearance_m; });
    };
    std::vector<double> ys;
    for (int k = 1;; ++k) {
      const double y = south_y_m() + k * config.facility_spacing_m;
      const double next = y + config.facility_spacing_m;
      if (next > north_y_m() - clearance_m) break;
      if (clear(y) && clear(next)) ys.push_back(y);
    }
    return ys;
  }

  // Junction ys for the chargers then the repair bays on the east aisle, from
  // the south end of the racks northward; a spot closer than half a spacing
  // to a crossing aisle is skipped so junctions never crowd each other.
  // Fewer than asked when the east aisle is too short.
  std::vector<double> facility_ys() const {
    const auto crossings = side_crossing_ys();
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
  // The outline's longer side over its shorter one.
  double aspect() const { return std::max(width_m(), height_m()) / std::min(width_m(), height_m()); }
  double height_m() const {
    return strip_top_y_m() + (lane_count() > 0 ? config.park_spur_m : 0.0) + config.margin_m;
  }
};

}  // namespace agvsim::detail
