// The warehouse of the paper's Section 5.1 (Figure 3), rebuilt from its text:
// Toward Energy-Efficient Routing of Multiple AGVs with Multi-Agent
// Reinforcement Learning, Sensors 2023 (82 x 66 m, 39 racks, faces A..Z,
// halt positions such as A02 and B12, door, park, power and repair centres).
// The figure itself is not available, so every dimension below is an
// assumption; data/paper/README.md explains each one.
//
// Header-only so that the generator program and the regeneration test build
// the very same layout without a library of their own.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace agvsim::paper {

struct PaperWarehouseConfig {
  double width_m = 82.0;   // Section 5.1: 82 x 66 m
  double height_m = 66.0;

  // 13 double-sided rows x 3 racks = the paper's 39 racks; 26 faces = A..Z.
  int rack_rows = 13;
  int racks_per_row = 3;
  int slots_per_rack = 8;             // 24 slots per face: 01-08, 09-16, 17-24
  double rack_depth_m = 2.0;          // east-west extent of a double-sided row
  double slot_pitch_m = 1.5;          // north-south length of one slot
  double narrow_aisle_width_m = 3.0;  // one AGV wide: no passing
  double cross_aisle_width_m = 3.0;   // between the racks of a row
  double west_margin_m = 2.0;         // wall to the west edge of the first narrow aisle

  double door_y_m = 2.0;          // door bays against the south wall
  double south_aisle_y_m = 6.0;   // centreline of the south main aisle
  double rack_block_y_m = 10.0;   // south end of the first rack of each row
  double north_aisle_y_m = 56.0;  // centreline of the north main aisle
  double park_y_m = 60.5;         // park spots between the north aisle and the wall

  // Main aisles carry a node every half rack pitch (2.5 m by default), so
  // every second node is a junction with a narrow aisle; "grid index" i sits
  // at x = centre of narrow aisle 0 + i * half pitch.
  std::vector<int> door_grid_indices = {3, 7, 11, 15, 19, 23};
  int first_park_grid_index = 1;
  int park_count = 30;  // one per AGV of the paper's 30-AGV fleet

  // East strip: a wide north-south aisle one rack pitch east of the last
  // narrow aisle, with the power and repair centres as spurs east of it.
  double facility_x_m = 77.5;
  int charger_count = 6;
  double first_charger_y_m = 10.0;
  double charger_spacing_m = 2.5;
  int repair_count = 2;
  double first_repair_y_m = 28.0;
  double repair_spacing_m = 3.0;
  Obstacle office{"office", "office", 76.0, 40.0, 6.0, 12.0};

  int narrow_lanes = 1;
  int wide_lanes = 2;  // cross and main aisles: AGVs pass each other
  // A node holds one AGV, so two AGVs meeting head-on on a single chain of
  // nodes cannot pass even on a wide aisle. The main and cross aisles are
  // therefore one-way, a circulation loop: south aisle eastbound, east strip
  // northbound, north aisle westbound, first cross aisle eastbound, second
  // westbound; the narrow rack aisles stay two-way and close the loop.
  bool one_way_wide_aisles = true;

  // Halt bays ("halt positions such as A02 and B12"): pockets at these slots,
  // on the aisle's east side for 02 and 20 and on its west side for 12, so
  // every rack segment of every aisle has one. None is a Table 1 slot.
  std::array<int, 3> halt_slots = {2, 12, 20};
};

// Letter of face f (0-based): 0 = A (west face of row 1), 1 = B (east face of row 1), ...
inline char face_letter(int face) { return static_cast<char>('A' + face); }

inline std::string slot_code(int face, int slot) {
  return fmt::format("{}{:02}", face_letter(face), slot);
}

namespace detail {

struct PaperBuilder {
  const PaperWarehouseConfig& config;
  Layout layout;

  double pitch_m() const { return config.narrow_aisle_width_m + config.rack_depth_m; }
  double grid_step_m() const { return pitch_m() / 2.0; }
  double aisle_x_m(int aisle) const {
    return config.west_margin_m + config.narrow_aisle_width_m / 2.0 + aisle * pitch_m();
  }
  double grid_x_m(int index) const { return aisle_x_m(0) + index * grid_step_m(); }
  int narrow_aisle_count() const { return config.rack_rows + 1; }
  int east_grid_index() const { return 2 * narrow_aisle_count(); }
  int north_grid_count() const {
    return std::max(east_grid_index() + 1, config.first_park_grid_index + config.park_count);
  }
  double rack_y_m(int rack) const {
    return config.rack_block_y_m +
           rack * (config.slots_per_rack * config.slot_pitch_m + config.cross_aisle_width_m);
  }
  double rack_length_m() const { return config.slots_per_rack * config.slot_pitch_m; }
  double cross_y_m(int cross) const {
    return rack_y_m(cross) + rack_length_m() + config.cross_aisle_width_m / 2.0;
  }
  double slot_y_m(int slot) const {  // slot is 1-based, 01 at the south end
    const int rack = (slot - 1) / config.slots_per_rack;
    const int within = (slot - 1) % config.slots_per_rack;
    return rack_y_m(rack) + (within + 0.5) * config.slot_pitch_m;
  }

  NodeIndex node(std::string id, NodeKind kind, Point at, std::vector<std::string> aliases = {}) {
    return layout.add_node(Node{std::move(id), kind, at, std::move(aliases)});
  }
  NodeIndex id(const std::string& name) const {
    const auto n = layout.find(name);
    assert(n && "the builder joins only nodes it has created");
    return *n;
  }
  // Wide aisles are one-way when config.one_way_wide_aisles: a is where traffic enters.
  void join(NodeIndex a, NodeIndex b, int lanes, bool dead_end = false) {
    Aisle aisle;
    if (lanes == config.wide_lanes && config.one_way_wide_aisles && !dead_end) {
      aisle.direction = AisleDirection::forward;
    }
    aisle.from = a;
    aisle.to = b;
    aisle.length_m = distance_m(layout.node(a).position, layout.node(b).position);
    aisle.lanes = lanes;
    layout.add_aisle(aisle);
  }

  void add_racks() {
    for (int row = 0; row < config.rack_rows; ++row) {
      const double x = aisle_x_m(row) + config.narrow_aisle_width_m / 2.0;
      for (int rack = 0; rack < config.racks_per_row; ++rack) {
        layout.add_obstacle(Obstacle{fmt::format("R{:02}-{}", row + 1, rack + 1), "rack", x,
                                     rack_y_m(rack), config.rack_depth_m, rack_length_m()});
      }
    }
    layout.add_obstacle(config.office);
  }

  void add_wide_aisles() {
    for (int i = 0; i <= east_grid_index(); ++i) {
      node(fmt::format("south-{:02}", i), NodeKind::waypoint, {grid_x_m(i), config.south_aisle_y_m});
      if (i > 0) join(id(fmt::format("south-{:02}", i - 1)), id(fmt::format("south-{:02}", i)), config.wide_lanes);
    }
    for (int i = 0; i < north_grid_count(); ++i) {
      node(fmt::format("north-{:02}", i), NodeKind::waypoint, {grid_x_m(i), config.north_aisle_y_m});
      // East of the east strip the north aisle is a dead end to the last park spots: two-way.
      if (i > 0) {
        join(id(fmt::format("north-{:02}", i)), id(fmt::format("north-{:02}", i - 1)),
             config.wide_lanes, i > east_grid_index());
      }
    }
    for (int cross = 0; cross + 1 < config.racks_per_row; ++cross) {
      std::optional<NodeIndex> west;
      for (int i = 0; i <= east_grid_index(); i += 2) {
        const auto here = node(fmt::format("cross{}-{:02}", cross + 1, i), NodeKind::waypoint,
                               {grid_x_m(i), cross_y_m(cross)});
        if (west) {
          if (cross % 2 == 0) join(*west, here, config.wide_lanes);
          else join(here, *west, config.wide_lanes);
        }
        west = here;
      }
    }
  }

  // The chain of one narrow aisle from the south main aisle to the north one.
  void add_narrow_aisle(int aisle) {
    const int slots = config.racks_per_row * config.slots_per_rack;
    const int west_face = 2 * aisle - 1;  // east face of row `aisle`; none for aisle 0
    const int east_face = 2 * aisle;      // west face of row `aisle + 1`; none for the last
    const bool has_west = aisle > 0;
    const bool has_east = aisle < config.rack_rows;
    const double x = aisle_x_m(aisle);
    const double half = config.narrow_aisle_width_m / 2.0;

    NodeIndex previous = id(fmt::format("south-{:02}", 2 * aisle));
    for (int slot = 1; slot <= slots; ++slot) {
      // 12 on the aisle's west side, 02 and 20 on its east side. A side without
      // a rack face (west of aisle 0, east of the last aisle) gets the pocket in
      // the free strip along the wall, named after the aisle's only face; so the
      // two faces of one rack never have pockets at the same slot.
      std::optional<int> halt_face;
      bool halt_on_west = false;
      for (std::size_t h = 0; h < config.halt_slots.size(); ++h) {
        if (config.halt_slots[h] != slot) continue;
        halt_on_west = h == 1;
        if (halt_on_west) halt_face = has_west ? west_face : east_face;
        else halt_face = has_east ? east_face : west_face;
      }
      std::vector<std::string> codes;
      if (has_west && halt_face != west_face) codes.push_back(slot_code(west_face, slot));
      if (has_east && halt_face != east_face) codes.push_back(slot_code(east_face, slot));
      const Point at{x, slot_y_m(slot)};
      NodeIndex here = 0;
      if (codes.empty()) {
        here = node(fmt::format("aisle{:02}-{:02}", aisle, slot), NodeKind::waypoint, at);
      } else {
        std::string first = codes.front();
        codes.erase(codes.begin());
        here = node(std::move(first), NodeKind::rack, at, std::move(codes));
      }
      join(previous, here, config.narrow_lanes);
      if (halt_face) {
        const double side = halt_on_west ? -half : half;
        const auto bay = node(slot_code(*halt_face, slot), NodeKind::halt, {x + side, at.y_m});
        join(here, bay, config.narrow_lanes);
      }
      previous = here;
      if (slot % config.slots_per_rack == 0) {
        const int rack = slot / config.slots_per_rack;  // the cross aisle north of this rack
        const std::string next = rack < config.racks_per_row
                                     ? fmt::format("cross{}-{:02}", rack, 2 * aisle)
                                     : fmt::format("north-{:02}", 2 * aisle);
        join(previous, id(next), config.narrow_lanes);
        previous = id(next);
      }
    }
  }

  void add_east_strip() {
    const int east = east_grid_index();
    const double x = grid_x_m(east);
    struct Stop {
      double y_m;
      std::string junction;  // node on the east aisle
      std::string spur;      // facility node, empty for a crossing
      NodeKind kind;
      std::string alias;
    };
    std::vector<Stop> stops;
    for (int c = 0; c < config.charger_count; ++c) {
      stops.push_back({config.first_charger_y_m + c * config.charger_spacing_m,
                       fmt::format("east-charger{}", c + 1), fmt::format("CHG{}", c + 1),
                       NodeKind::charger, "Charger"});
    }
    for (int r = 0; r < config.repair_count; ++r) {
      stops.push_back({config.first_repair_y_m + r * config.repair_spacing_m,
                       fmt::format("east-repair{}", r + 1), fmt::format("REP{}", r + 1),
                       NodeKind::repair, "Repair"});
    }
    for (int cross = 0; cross + 1 < config.racks_per_row; ++cross) {
      stops.push_back({cross_y_m(cross), fmt::format("cross{}-{:02}", cross + 1, east), "",
                       NodeKind::waypoint, ""});
    }
    std::stable_sort(stops.begin(), stops.end(),
                     [](const Stop& a, const Stop& b) { return a.y_m < b.y_m; });
    NodeIndex previous = id(fmt::format("south-{:02}", east));
    for (const auto& stop : stops) {
      NodeIndex here = 0;
      if (stop.spur.empty()) {
        here = id(stop.junction);
      } else {
        here = node(stop.junction, NodeKind::waypoint, {x, stop.y_m});
      }
      join(previous, here, config.wide_lanes);
      if (!stop.spur.empty()) {
        const auto facility =
            node(stop.spur, stop.kind, {config.facility_x_m, stop.y_m}, {stop.alias});
        join(here, facility, config.narrow_lanes);
      }
      previous = here;
    }
    join(previous, id(fmt::format("north-{:02}", east)), config.wide_lanes);
  }

  void add_doors_and_parks() {
    for (std::size_t d = 0; d < config.door_grid_indices.size(); ++d) {
      const int i = config.door_grid_indices[d];
      const auto door = node(fmt::format("DOOR{}", d + 1), NodeKind::door,
                             {grid_x_m(i), config.door_y_m}, {"Door"});
      join(id(fmt::format("south-{:02}", i)), door, config.narrow_lanes);
    }
    for (int p = 0; p < config.park_count; ++p) {
      const int i = config.first_park_grid_index + p;
      const auto park = node(fmt::format("PARK{:02}", p + 1), NodeKind::park,
                             {grid_x_m(i), config.park_y_m}, {"Park"});
      join(id(fmt::format("north-{:02}", i)), park, config.narrow_lanes);
    }
  }
};

}  // namespace detail

inline Layout build_paper_warehouse(const PaperWarehouseConfig& config = {}) {
  assert(config.rack_rows <= 13 && "faces are lettered A..Z");
  detail::PaperBuilder builder{config, {}};
  builder.layout.set_outline({config.width_m, config.height_m});
  builder.add_racks();
  builder.add_wide_aisles();
  for (int aisle = 0; aisle < builder.narrow_aisle_count(); ++aisle) builder.add_narrow_aisle(aisle);
  builder.add_east_strip();
  builder.add_doors_and_parks();
  return std::move(builder.layout);
}

}  // namespace agvsim::paper
