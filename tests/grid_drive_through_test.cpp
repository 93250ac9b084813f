// The generator's drive-through style (grid_warehouse_for_fleet's default):
// no trap on any fleet size, every door, charger and repair bay left by
// another aisle than it is entered by, rack slots in pockets, a square-ish
// outline, doors on both main aisles growing with the fleet, capacity for
// the sized rate, the same layout every time, and a short shift that ends
// with every order served and no gridlock.
#include "agvsim/core/order_stream.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/connectivity.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/graph/layout_traps.hpp"
#include "agvsim/policies/registry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <algorithm>
#include <optional>
#include <cstddef>
#include <string>
#include <vector>

namespace agvsim {
namespace {

class DriveThroughFleet : public ::testing::TestWithParam<std::size_t> {};

TEST_P(DriveThroughFleet, HasNoTrapAndIsOneComponent) {
  const auto layout = make_grid_warehouse(grid_warehouse_for_fleet(GetParam()));
  EXPECT_EQ(strong_component_count(layout), 1u);
  const auto traps = find_layout_traps(layout);
  EXPECT_TRUE(traps.empty()) << traps.size() << " traps, the first: " << traps.front().message;
}

TEST_P(DriveThroughFleet, LeavesEveryDoorChargerAndRepairBayByAnotherAisle) {
  const auto layout = make_grid_warehouse(grid_warehouse_for_fleet(GetParam()));
  for (const auto kind : {NodeKind::door, NodeKind::charger, NodeKind::repair}) {
    ASSERT_FALSE(layout.nodes_of_kind(kind).empty());
    for (const auto n : layout.nodes_of_kind(kind)) {
      const auto in = layout.arcs_into(n);
      const auto out = layout.arcs_from(n);
      ASSERT_EQ(in.size(), 1u) << layout.node(n).id;
      ASSERT_EQ(out.size(), 1u) << layout.node(n).id;
      EXPECT_NE(in.front().to, out.front().to) << layout.node(n).id;  // arcs_into: `to` is the other end
      EXPECT_NE(in.front().aisle, out.front().aisle) << layout.node(n).id;
      EXPECT_EQ(layout.aisle(out.front().aisle).direction, AisleDirection::forward) << layout.node(n).id;
    }
  }
}

TEST_P(DriveThroughFleet, PutsEveryRackSlotInAPocketOffItsAisle) {
  const auto layout = make_grid_warehouse(grid_warehouse_for_fleet(GetParam()));
  for (const auto n : layout.nodes_of_kind(NodeKind::rack)) {
    const auto out = layout.arcs_from(n);
    ASSERT_EQ(out.size(), 1u) << layout.node(n).id;
    EXPECT_EQ(layout.node(out.front().to).kind, NodeKind::waypoint) << layout.node(n).id;
  }
}

TEST_P(DriveThroughFleet, IsSquareIshAndSizedForItsRate) {
  const std::size_t agvs = GetParam();
  const FleetSizing sizing;
  const auto config = grid_warehouse_for_fleet(agvs, sizing);
  const auto outline = make_grid_warehouse(config).outline();
  const double aspect = std::max(outline.width_m, outline.height_m) / std::min(outline.width_m, outline.height_m);
  EXPECT_LE(aspect, sizing.max_aspect) << outline.width_m << " x " << outline.height_m;
  EXPECT_GE(config.door_count, 1);
  EXPECT_GE(config.north_door_count, 1);
  EXPECT_GE(grid_warehouse_capacity(config, sizing).orders_per_hour(),
            static_cast<double>(agvs) * sizing.orders_per_agv_hour);
}

INSTANTIATE_TEST_SUITE_P(Fleets, DriveThroughFleet, ::testing::Values(10, 30, 100, 300, 1000));

TEST(DriveThrough, GrowsTheDoorsWithTheFleetOnBothMainAisles) {
  int previous = 0;
  for (const std::size_t agvs : std::vector<std::size_t>{30, 100, 300, 1000}) {
    const auto config = grid_warehouse_for_fleet(agvs);
    const int doors = grid_warehouse_capacity(config).doors;  // the main aisles' and the bands'
    EXPECT_EQ(static_cast<std::size_t>(doors),
              make_grid_warehouse(config).nodes_of_kind(NodeKind::door).size()) << agvs;
    EXPECT_GT(doors, previous) << agvs;
    EXPECT_LE(config.door_count - config.north_door_count, 1) << agvs;
    previous = doors;
  }
  // 1,000 AGVs are sized for 4,375 orders/h; with the default sizing that is
  // ceil(4,375 x 0.8 door visits per order / 60 visits per door-hour) = 59.
  const FleetSizing sizing;
  const double rate = 1000 * sizing.orders_per_agv_hour;
  EXPECT_EQ(previous, static_cast<int>(std::ceil(rate * sizing.door_visits_per_order / sizing.door_visits_per_hour)));
  EXPECT_EQ(previous, 59);
}

// Park spots are pockets beside the narrow aisles, between the main aisles,
// and the first N of them (the homes of a fleet of N) lie in every block row.
TEST_P(DriveThroughFleet, SpreadsTheParkSpotsOverTheRackArea) {
  const std::size_t agvs = GetParam();
  const auto config = grid_warehouse_for_fleet(agvs);
  const auto layout = make_grid_warehouse(config);
  std::optional<double> south_y_m, north_y_m;
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    if (layout.node(n).id.rfind("south-", 0) == 0) south_y_m = layout.node(n).position.y_m;
    if (layout.node(n).id.rfind("north-", 0) == 0) north_y_m = layout.node(n).position.y_m;
  }
  ASSERT_TRUE(south_y_m && north_y_m);
  auto parks = layout.nodes_of_kind(NodeKind::park);
  ASSERT_EQ(parks.size(), static_cast<std::size_t>(config.park_count));
  std::sort(parks.begin(), parks.end(), [&](NodeIndex a, NodeIndex b) { return layout.node(a).id < layout.node(b).id; });
  std::vector<double> home_ys;
  for (std::size_t i = 0; i < parks.size(); ++i) {
    const auto park = parks[i];
    const auto out = layout.arcs_from(park);
    ASSERT_EQ(out.size(), 1u) << layout.node(park).id;
    EXPECT_EQ(layout.node(out.front().to).id.rfind("aisle", 0), 0u) << layout.node(park).id;
    EXPECT_GT(layout.node(park).position.y_m, *south_y_m);
    EXPECT_LT(layout.node(park).position.y_m, *north_y_m);
    if (i < agvs) home_ys.push_back(layout.node(park).position.y_m);
  }
  // Every block row holds at least one home: rows are rack_length + a cross aisle (or a band) apart.
  std::sort(home_ys.begin(), home_ys.end());
  const double row_pitch_m = config.slots_per_rack * config.slot_pitch_m + config.cross_aisle_width_m;
  const double bands_m = config.band_lane_gap_m;
  for (std::size_t i = 1; i < home_ys.size(); ++i) {
    EXPECT_LE(home_ys[i] - home_ys[i - 1], row_pitch_m + bands_m) << agvs;
  }
}

// Large fleets get door bands: a band every FleetSizing::rows_per_band block
// rows, as many doors in each as the doors divided by the door lines (both
// main aisles and every band), each band door entered from one of the
// band's lanes and left to the other, alternately northbound and southbound.
TEST(DriveThrough, PutsDoorBandsThroughTheRackAreaOfALargeFleet) {
  const FleetSizing sizing;
  const auto config = grid_warehouse_for_fleet(1000, sizing);
  const int bands = (config.block_rows - 1) / sizing.rows_per_band;
  ASSERT_GE(bands, 2);
  const int doors = grid_warehouse_capacity(config, sizing).doors;
  EXPECT_EQ(doors, 59);
  EXPECT_EQ(config.band_door_count, doors / (2 + bands));
  EXPECT_EQ(config.door_count + config.north_door_count + bands * config.band_door_count, doors);
  const auto layout = make_grid_warehouse(config);
  int northbound = 0;
  int southbound = 0;
  for (const auto door : layout.nodes_of_kind(NodeKind::door)) {
    const auto queue = layout.arcs_into(door).front().to;
    const auto from = layout.arcs_into(queue).front().to;
    const auto to = layout.arcs_from(door).front().to;
    const std::string& from_id = layout.node(from).id;
    const std::string& to_id = layout.node(to).id;
    if (from_id.rfind("south-", 0) == 0 || from_id.rfind("north-", 0) == 0) continue;  // a main aisle's
    // cross<k>-<g> is a band's lower lane, band<k>-<g> its upper one.
    const bool up = from_id.rfind("cross", 0) == 0;
    EXPECT_EQ(to_id.rfind(up ? "band" : "cross", 0), 0u) << layout.node(door).id << ": " << from_id << " -> " << to_id;
    EXPECT_EQ(from_id.substr(from_id.find_first_of("0123456789")), to_id.substr(to_id.find_first_of("0123456789")))
        << layout.node(door).id;  // the same band, the same g
    (layout.node(to).position.y_m > layout.node(from).position.y_m ? northbound : southbound) += 1;
  }
  EXPECT_EQ(northbound + southbound, bands * config.band_door_count);
  EXPECT_LE(std::abs(northbound - southbound), bands);
}

// The drive-through style gives a fleet of N (1 + N / fleet_doubling_nodes)
// times the paper's nodes per AGV (rack slots and waypoints, 434 for 30).
TEST_P(DriveThroughFleet, HasTheNodesPerAgvTheSizingRuleGives) {
  const std::size_t agvs = GetParam();
  const FleetSizing sizing;
  const auto layout = make_grid_warehouse(grid_warehouse_for_fleet(agvs, sizing));
  const auto fleet = static_cast<double>(agvs);
  const double wanted = fleet * (1.0 + fleet / sizing.fleet_doubling_nodes) / sizing.agvs_per_aisle_node;
  const auto nodes = layout.nodes_of_kind(NodeKind::rack).size() + layout.nodes_of_kind(NodeKind::waypoint).size();
  EXPECT_GE(static_cast<double>(nodes), std::ceil(wanted) - 1e-9);
  EXPECT_LE(static_cast<double>(nodes), 1.5 * wanted);  // and not much emptier
}

TEST(DriveThrough, BuildsTheSameLayoutEveryTime) {
  const auto a = make_grid_warehouse(grid_warehouse_for_fleet(100));
  const auto b = make_grid_warehouse(grid_warehouse_for_fleet(100));
  ASSERT_EQ(a.node_count(), b.node_count());
  ASSERT_EQ(a.aisle_count(), b.aisle_count());
  for (NodeIndex n = 0; n < a.node_count(); ++n) {
    EXPECT_EQ(a.node(n).id, b.node(n).id);
    EXPECT_EQ(a.node(n).position.x_m, b.node(n).position.x_m);
    EXPECT_EQ(a.node(n).position.y_m, b.node(n).position.y_m);
  }
  for (std::size_t i = 0; i < a.aisle_count(); ++i) {
    EXPECT_EQ(a.aisles()[i].from, b.aisles()[i].from);
    EXPECT_EQ(a.aisles()[i].to, b.aisles()[i].to);
  }
}

TEST(DriveThrough, KeepsTheCompactStyleAsItWas) {
  const auto config = grid_warehouse_for_fleet(1000, compact_fleet_sizing());
  EXPECT_FALSE(config.drive_through_bays);
  EXPECT_FALSE(config.rack_pockets);
  EXPECT_EQ(config.door_count, 34);  // the 174 x 827 m layout of issue 19
  EXPECT_EQ(config.north_door_count, 0);
}

// 60 AGVs, a 10-minute burst of orders at the sized rate, run until done.
TEST(DriveThrough, ServesAShortShiftOfSixtyAgvsWithoutGridlock) {
  constexpr std::size_t kAgvs = 60;
  const FleetSizing sizing;
  const Layout layout = make_grid_warehouse(grid_warehouse_for_fleet(kAgvs, sizing));
  OrderStreamConfig stream;
  stream.hours = 10.0 / 60.0;
  stream.rate_per_hour = static_cast<double>(kAgvs) * sizing.orders_per_agv_hour;
  stream.seed = 1;
  const auto orders = generate_orders(layout, stream);
  ASSERT_GT(orders.size(), 20u);
  for (const char* name : {"shortest", "dstar-lite"}) {
    SimulationConfig config;
    config.agv_count = kAgvs;
    config.seed = 1;
    config.unresolvable_deadlock_retry_s = 5.0;
    auto policy = make_policy(name, layout, 1);
    Simulation sim(layout, orders, config, *policy, nullptr, make_dispatcher("fifo-nearest"));
    const RunResult result = sim.run();
    EXPECT_EQ(result.status, RunStatus::completed) << name;
    EXPECT_TRUE(result.gridlocks.empty()) << name;
    EXPECT_GE(static_cast<double>(result.tasks_completed), 0.99 * static_cast<double>(orders.size())) << name;
  }
}

}  // namespace
}  // namespace agvsim
