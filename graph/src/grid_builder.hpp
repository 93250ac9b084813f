// The generated warehouse's builder (grid_warehouse.hpp), shared by the
// files that lay out its parts: grid_warehouse.cpp the racks and aisles,
// grid_warehouse_bays.cpp the side aisles, doors, chargers and park spots.
// Internal to the graph library.
#pragma once

#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/graph/layout.hpp"

#include "grid_geometry.hpp"

#include <string>
#include <utility>
#include <vector>

namespace agvsim::detail {

// Readable ids keep at least two digits, as the paper's do (A01, south-07).
std::string padded(long long value, int width);
int id_width(long long largest);
// Face 0 = A, 25 = Z, 26 = AA, ... (spreadsheet columns).
std::string face_code(int face);

struct GridBuilder {
  explicit GridBuilder(const GridWarehouseConfig& grid) : config(grid) {}

  const GridWarehouseConfig& config;
  GridGeometry geometry{config};
  Layout layout;
  int g_width = id_width(geometry.east_g());
  int slot_width = id_width(geometry.slots_per_face());
  int aisle_width = id_width(config.block_columns);
  int park_width = id_width(config.park_count);

  std::vector<NodeIndex> south, north;
  std::vector<std::vector<NodeIndex>> cross;  // [cross][g / 2]
  // Door bands: [cross][g], both lanes at every g; empty for a plain cross aisle.
  std::vector<std::vector<NodeIndex>> band_lower, band_upper;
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

  void add_racks();
  std::vector<NodeIndex> add_main_aisle(const std::string& prefix, double y_m, bool eastbound);
  void add_wide_aisles();
  void add_narrow_aisle(int aisle);
  void add_park_connectors();
  void add_west_strip();
  void add_drive_through_facilities(bool east, std::vector<Stop>& stops);
  void add_east_strip();
  void add_door_loop(int number, int g, bool north_side);
  void add_band_door(int number, int cross_index, int g, bool northbound);
  void add_lane_chargers();
  void add_doors_and_parks();
};

}  // namespace agvsim::detail
