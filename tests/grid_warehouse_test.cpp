// The generated warehouse for scaling studies: what it contains, that every
// node reaches every other, and that grid_warehouse_for_fleet makes room.
#include "../data/paper/paper_warehouse.hpp"

#include "agvsim/graph/connectivity.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim {
namespace {

std::size_t count_of(const Layout& layout, NodeKind kind) { return layout.nodes_of_kind(kind).size(); }

std::size_t aisle_nodes(const Layout& layout) {
  return count_of(layout, NodeKind::waypoint) + count_of(layout, NodeKind::rack);
}

GridWarehouseConfig small_config() {
  GridWarehouseConfig config;
  config.block_rows = 2;
  config.block_columns = 4;
  config.slots_per_rack = 6;
  config.halts_per_rack = 2;
  config.park_count = 25;  // more than one park lane holds (2 x 10: 11 nodes, 1 connector)
  config.door_count = 3;
  config.charger_count = 4;
  config.repair_count = 1;
  return config;
}

TEST(GridWarehouse, HasAsManyNodesOfEachKindAsConfigured) {
  const auto config = small_config();
  const auto layout = make_grid_warehouse(config);
  EXPECT_EQ(count_of(layout, NodeKind::park), 25u);
  EXPECT_EQ(count_of(layout, NodeKind::door), 3u);
  EXPECT_EQ(count_of(layout, NodeKind::charger), 4u);
  EXPECT_EQ(count_of(layout, NodeKind::repair), 1u);
  // Two halt bays per rack segment of each of the 5 narrow aisles, 2 blocks.
  EXPECT_EQ(count_of(layout, NodeKind::halt), 5u * 2u * 2u);
  // One node per slot position along each narrow aisle: 5 aisles x 12 slots.
  std::size_t slot_nodes = 0;
  for (const auto& node : layout.nodes()) {
    if (node.id.rfind("aisle", 0) == 0 || node.kind == NodeKind::rack) ++slot_nodes;
  }
  EXPECT_EQ(slot_nodes, 5u * 12u);
  std::size_t racks = 0;
  for (const auto& obstacle : layout.obstacles()) racks += obstacle.kind == "rack" ? 1 : 0;
  EXPECT_EQ(racks, 4u * 2u);
}

TEST(GridWarehouse, NamesFacilitiesWithThePapersAliases) {
  const auto layout = make_grid_warehouse(small_config());
  EXPECT_EQ(layout.resolve("Door").size(), 3u);
  EXPECT_EQ(layout.resolve("Charger").size(), 4u);
  EXPECT_EQ(layout.resolve("Repair").size(), 1u);
  EXPECT_EQ(layout.resolve("Park").size(), 25u);
  ASSERT_TRUE(layout.find("DOOR1"));
  ASSERT_TRUE(layout.find("CHG4"));
  ASSERT_TRUE(layout.find("REP1"));
  ASSERT_TRUE(layout.find("PARK01"));
  ASSERT_TRUE(layout.find("PARK25"));
  EXPECT_EQ(layout.node(*layout.find("PARK25")).kind, NodeKind::park);
}

TEST(GridWarehouse, WithDefaultsNamesSlotsLikeThePaperFromA01ToZ24) {
  const auto layout = make_grid_warehouse({});
  for (const char* code : {"A01", "B05", "C05", "M17", "Y24", "Z24"}) {
    const auto nodes = layout.resolve(code);
    ASSERT_EQ(nodes.size(), 1u) << code;
    const auto kind = layout.node(nodes.front()).kind;
    EXPECT_TRUE(kind == NodeKind::rack || kind == NodeKind::halt) << code;
  }
  EXPECT_TRUE(layout.resolve("AA01").empty());  // 13 columns have 26 faces only
}

TEST(GridWarehouse, LettersFacesBeyondZLikeSpreadsheetColumns) {
  GridWarehouseConfig config;
  config.block_columns = 20;  // 40 faces: A..Z, AA..AN
  const auto layout = make_grid_warehouse(config);
  EXPECT_EQ(layout.resolve("AN24").size(), 1u);
  EXPECT_EQ(layout.resolve("AA01").size(), 1u);
  EXPECT_TRUE(layout.resolve("AO01").empty());
}

TEST(GridWarehouse, IsOneStronglyConnectedComponent) {
  EXPECT_EQ(strong_component_count(make_grid_warehouse(small_config())), 1u);
  EXPECT_EQ(strong_component_count(make_grid_warehouse({})), 1u);
}

TEST(GridWarehouse, MakesWideAislesOneWayAndNarrowAislesAndSpursTwoWay) {
  const auto config = small_config();
  const auto layout = make_grid_warehouse(config);
  std::size_t one_way = 0;
  for (const auto& aisle : layout.aisles()) {
    if (aisle.lanes == config.wide_lanes) {
      EXPECT_EQ(aisle.direction, AisleDirection::forward);
      ++one_way;
    } else {
      EXPECT_EQ(aisle.direction, AisleDirection::both);
    }
  }
  EXPECT_GT(one_way, 0u);
  // A stopping place hangs off exactly one aisle node: standing there blocks nobody.
  for (const auto kind : {NodeKind::halt, NodeKind::park, NodeKind::door, NodeKind::charger,
                          NodeKind::repair}) {
    for (const auto n : layout.nodes_of_kind(kind)) {
      const auto out = layout.arcs_from(n);
      ASSERT_EQ(out.size(), 1u) << layout.node(n).id;
      EXPECT_EQ(layout.aisle(out.front().aisle).lanes, config.narrow_lanes);
    }
  }
}

// The narrow aisle leaving south-GG northward: its first slot node, if that arc exists.
std::optional<NodeIndex> north_out_of(const Layout& layout, const std::string& south_id) {
  const auto south = *layout.find(south_id);
  for (const auto& arc : layout.arcs_from(south)) {
    if (layout.node(arc.to).position.x_m == layout.node(south).position.x_m) return arc.to;
  }
  return std::nullopt;
}

TEST(GridWarehouse, MakesEveryNthNarrowAisleOneWayAlternatelyNorthAndSouth) {
  auto config = small_config();
  config.one_way_aisle_every = 2;  // aisles 1 (north) and 3 (south) of 0..4
  const auto layout = make_grid_warehouse(config);
  // Narrow aisle k starts at south-(2k + 2).
  ASSERT_TRUE(north_out_of(layout, "south-04"));
  EXPECT_FALSE(layout.arc_between(*north_out_of(layout, "south-04"), *layout.find("south-04")));
  EXPECT_FALSE(north_out_of(layout, "south-08"));
  const auto two_way = north_out_of(layout, "south-06");
  ASSERT_TRUE(two_way);
  EXPECT_TRUE(layout.arc_between(*two_way, *layout.find("south-06")));
  EXPECT_EQ(strong_component_count(layout), 1u);
}

TEST(GridWarehouse, LetsEveryParkedAgvReachTheNorthAisleWithoutCrossingThePark) {
  // Park lanes north of everything (the drive-through style puts the park
  // spots beside the narrow aisles instead).
  auto config = grid_warehouse_for_fleet(300);
  config.parks_in_rack_area = false;
  const auto layout = make_grid_warehouse(config);
  std::vector<NodeIndex> north;
  std::set<double> lane_ys;
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const auto& node = layout.node(n);
    if (node.id.rfind("north-", 0) == 0) north.push_back(n);
    if (node.id.rfind("lane", 0) == 0) lane_ys.insert(node.position.y_m);
  }
  ASSERT_GT(lane_ys.size(), 1u);
  // Out of the spot, west along its lane to the next southbound connector
  // (every second one), down through the lanes.
  const double step_m = (config.narrow_aisle_width_m + config.rack_depth_m) / 2.0;
  // The north doors' row, when there is one, lies between the aisle and the lanes.
  const double doors_m = config.north_door_count > 0 ? config.door_spur_m : 0.0;
  const double bound_m = config.park_spur_m + 2.0 * config.park_connector_spacing * step_m +
                         static_cast<double>(lane_ys.size()) * config.park_lane_spacing_m + doors_m;
  RoutePlanner planner(layout);
  for (const auto park : layout.nodes_of_kind(NodeKind::park)) {
    const auto route = planner.shortest_route_to_any(park, north);
    ASSERT_TRUE(route.found()) << layout.node(park).id;
    EXPECT_LE(route.length_m, bound_m + 1e-9) << layout.node(park).id;
  }
}

TEST(GridWarehouse, KeepsEveryNodeAndRackInsideTheOutline) {
  for (const auto& config : {small_config(), grid_warehouse_for_fleet(300)}) {
    const auto layout = make_grid_warehouse(config);
    const auto outline = layout.outline();
    ASSERT_TRUE(layout.has_explicit_outline());
    for (const auto& node : layout.nodes()) {
      EXPECT_GT(node.position.x_m, 0.0) << node.id;
      EXPECT_LT(node.position.x_m, outline.width_m) << node.id;
      EXPECT_GT(node.position.y_m, 0.0) << node.id;
      EXPECT_LT(node.position.y_m, outline.height_m) << node.id;
    }
    for (const auto& rack : layout.obstacles()) {
      EXPECT_GE(rack.x_m, 0.0);
      EXPECT_LE(rack.x_m + rack.width_m, outline.width_m);
      EXPECT_GE(rack.y_m, 0.0);
      EXPECT_LE(rack.y_m + rack.height_m, outline.height_m);
    }
  }
}

TEST(GridWarehouse, GivesNoTwoNodesTheSamePosition) {
  const auto layout = make_grid_warehouse(grid_warehouse_for_fleet(100));
  std::set<std::pair<double, double>> seen;
  for (const auto& node : layout.nodes()) {
    EXPECT_TRUE(seen.insert({node.position.x_m, node.position.y_m}).second) << node.id;
  }
}

TEST(GridWarehouse, RoutesFromEveryDoorToEveryRackAndBack) {
  const auto layout = make_grid_warehouse(small_config());
  RoutePlanner planner(layout);
  const auto racks = layout.nodes_of_kind(NodeKind::rack);
  ASSERT_FALSE(racks.empty());
  for (const auto door : layout.nodes_of_kind(NodeKind::door)) {
    const auto to_door = planner.distances_to(door);
    for (const auto rack : racks) {
      EXPECT_TRUE(planner.shortest_route(door, rack).found())
          << layout.node(door).id << " -> " << layout.node(rack).id;
      EXPECT_LT(to_door[rack], kUnreachable) << layout.node(rack).id;
    }
  }
}

TEST(GridWarehouse, RefusesConfigsThatCannotBeBuilt) {
  auto no_columns = small_config();
  no_columns.block_columns = 0;
  EXPECT_THROW(make_grid_warehouse(no_columns), std::invalid_argument);
  auto too_many_doors = small_config();
  too_many_doors.door_count = 100;  // the south aisle has 11 places
  EXPECT_THROW(make_grid_warehouse(too_many_doors), std::invalid_argument);
  auto too_many_chargers = small_config();
  too_many_chargers.charger_count = 500;
  EXPECT_THROW(make_grid_warehouse(too_many_chargers), std::invalid_argument);
  auto crowded_lanes = small_config();
  crowded_lanes.park_lane_spacing_m = 2.0 * crowded_lanes.park_spur_m;
  EXPECT_THROW(make_grid_warehouse(crowded_lanes), std::invalid_argument);
  EXPECT_THROW(grid_warehouse_for_fleet(0), std::invalid_argument);
}

class GridWarehouseForFleet : public ::testing::TestWithParam<std::size_t> {};

TEST_P(GridWarehouseForFleet, HasAParkSpotPerAgvChargersAndDoorsAndIsConnected) {
  const std::size_t agvs = GetParam();
  const auto config = grid_warehouse_for_fleet(agvs);
  const auto layout = make_grid_warehouse(config);
  EXPECT_GE(count_of(layout, NodeKind::park), agvs);
  EXPECT_GE(count_of(layout, NodeKind::charger), agvs / 5);
  EXPECT_GE(count_of(layout, NodeKind::charger), 1u);
  EXPECT_GE(count_of(layout, NodeKind::door), 1u);
  EXPECT_GE(count_of(layout, NodeKind::repair), 1u);
  EXPECT_EQ(strong_component_count(layout), 1u);
}

TEST_P(GridWarehouseForFleet, IsNoMoreCrowdedThanThePapersMap) {
  const std::size_t agvs = GetParam();
  const auto paper = paper::build_paper_warehouse();
  const double paper_density = 30.0 / static_cast<double>(aisle_nodes(paper));
  const auto config = grid_warehouse_for_fleet(agvs);
  const auto layout = make_grid_warehouse(config);
  EXPECT_LE(grid_rack_area_aisle_nodes(config), aisle_nodes(layout));
  EXPECT_LE(static_cast<double>(agvs) / static_cast<double>(aisle_nodes(layout)), paper_density);
  // ... and not absurdly empty: within a factor two of the paper's crowding.
  EXPECT_GE(static_cast<double>(agvs) / static_cast<double>(aisle_nodes(layout)),
            paper_density / 2.0);
}

TEST_P(GridWarehouseForFleet, LeavesNoTwoWayAisleButSpursSoNoAgvsMeetHeadOn) {
  const auto layout = make_grid_warehouse(grid_warehouse_for_fleet(GetParam()));
  for (const auto& aisle : layout.aisles()) {
    if (aisle.direction == AisleDirection::forward) continue;
    // A spur ends at a stopping place with no other aisle (a halt, a park
    // spot, a rack pocket of the drive-through style).
    const auto is_stop = [&](NodeIndex n) {
      return layout.node(n).kind != NodeKind::waypoint && layout.arcs_from(n).size() == 1;
    };
    const bool spur = is_stop(aisle.from) || is_stop(aisle.to);
    EXPECT_TRUE(spur) << layout.node(aisle.from).id << " - " << layout.node(aisle.to).id;
  }
}

INSTANTIATE_TEST_SUITE_P(Fleets, GridWarehouseForFleet, ::testing::Values(10, 30, 100, 300, 1000));

TEST(GridWarehouseForFleetGrowth, GrowsTheWarehouseWithTheFleet) {
  const auto small = make_grid_warehouse(grid_warehouse_for_fleet(30));
  const auto large = make_grid_warehouse(grid_warehouse_for_fleet(300));
  EXPECT_GT(aisle_nodes(large), 8 * aisle_nodes(small));
  EXPECT_GT(large.outline().width_m * large.outline().height_m,
            5.0 * small.outline().width_m * small.outline().height_m);
}

}  // namespace
}  // namespace agvsim
