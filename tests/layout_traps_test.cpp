// Layout traps (layout_traps.hpp): one minimal layout per kind, the nearby
// layouts that are no trap, and the shipped and generated warehouses.
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/graph/layout_traps.hpp"
#include "agvsim/io/layout_io.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace agvsim {
namespace {

// A small layout in code: a wide two-way loop of four junctions (no trap by
// itself), a park spot off one of them, and whatever a test adds.
class TrapLayout {
 public:
  TrapLayout() {
    for (const char* id : {"J1", "J2", "J3", "J4"}) node(id);
    wide("J1", "J2");
    wide("J2", "J3");
    wide("J3", "J4");
    wide("J4", "J1");
    node("PARK1", NodeKind::park);
    narrow("J1", "PARK1", 3.0);
  }

  NodeIndex node(const std::string& id, NodeKind kind = NodeKind::waypoint) {
    return layout_.add_node(Node{id, kind, Point{0.0, 0.0}, {}});
  }
  AisleIndex narrow(const std::string& a, const std::string& b, double length_m = 2.0) {
    return join(a, b, length_m, AisleDirection::both, 1);
  }
  AisleIndex one_way(const std::string& a, const std::string& b, double length_m = 2.0) {
    return join(a, b, length_m, AisleDirection::forward, 1);
  }
  AisleIndex wide(const std::string& a, const std::string& b, double length_m = 10.0) {
    return join(a, b, length_m, AisleDirection::both, 2);
  }
  NodeIndex at(const std::string& id) const { return *layout_.find(id); }
  const Layout& layout() const { return layout_; }

 private:
  AisleIndex join(const std::string& a, const std::string& b, double length_m, AisleDirection direction,
                  int lanes) {
    return layout_.add_aisle(Aisle{at(a), at(b), length_m, direction, kNoSpeedLimit, lanes});
  }
  Layout layout_;
};

std::vector<LayoutTrap> of_kind(const std::vector<LayoutTrap>& traps, LayoutTrapKind kind) {
  std::vector<LayoutTrap> found;
  for (const auto& t : traps) {
    if (t.kind == kind) found.push_back(t);
  }
  return found;
}

std::string listed(const std::vector<LayoutTrap>& traps) {
  std::string text;
  for (const auto& t : traps) text += "\n  " + std::string(to_string(t.kind)) + ": " + t.message;
  return text;
}

TEST(LayoutTraps, TheLoopWithAParkSpurHasNone) {
  const TrapLayout l;
  const auto traps = find_layout_traps(l.layout());
  EXPECT_TRUE(traps.empty()) << listed(traps);
}

TEST(LayoutTraps, FindsNodesFromWhichNoParkSpotCanBeReached) {
  TrapLayout l;
  l.node("X");
  l.one_way("J2", "X");  // in, never out
  const auto traps = find_layout_traps(l.layout());
  const auto found = of_kind(traps, LayoutTrapKind::no_park_or_charger);
  ASSERT_EQ(found.size(), 1u) << listed(traps);
  EXPECT_EQ(found[0].node, l.at("X"));
  EXPECT_NE(found[0].message.find("no park spot can be reached from waypoint 'X'"), std::string::npos)
      << found[0].message;
}

TEST(LayoutTraps, FindsNodesFromWhichNoChargerCanBeReached) {
  TrapLayout l;
  l.node("CHG1", NodeKind::charger);
  l.one_way("CHG1", "J3");  // AGVs can leave the charger but never drive to it
  const auto traps = find_layout_traps(l.layout());
  const auto found = of_kind(traps, LayoutTrapKind::no_park_or_charger);
  ASSERT_EQ(found.size(), 5u) << listed(traps);  // the loop and the park spot
  EXPECT_EQ(found[0].node, l.at("J1"));
  EXPECT_NE(found[0].message.find("no charger can be reached from waypoint 'J1': an AGV there goes flat"),
            std::string::npos)
      << found[0].message;
}

TEST(LayoutTraps, SaysWhenNeitherAParkSpotNorAChargerCanBeReached) {
  TrapLayout l;
  l.node("CHG1", NodeKind::charger);
  l.node("Z");
  l.narrow("J3", "CHG1");
  l.one_way("CHG1", "Z");
  const auto found = of_kind(find_layout_traps(l.layout()), LayoutTrapKind::no_park_or_charger);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].node, l.at("Z"));
  EXPECT_NE(found[0].message.find("neither a park spot nor a charger"), std::string::npos) << found[0].message;
}

TEST(LayoutTraps, SkipsTheParkAndChargerCheckWithoutParksOrChargers) {
  Layout grid;
  grid.add_node(Node{"a", NodeKind::waypoint, {0, 0}, {}});
  grid.add_node(Node{"b", NodeKind::waypoint, {1, 0}, {}});
  grid.add_aisle(Aisle{0, 1, 1.0, AisleDirection::forward, kNoSpeedLimit, 1});
  EXPECT_TRUE(of_kind(find_layout_traps(grid), LayoutTrapKind::no_park_or_charger).empty());
}

TEST(LayoutTraps, FindsADeadEndDoorBayOnAOneLaneAisle) {
  TrapLayout l;
  l.node("x");
  l.node("DOOR1", NodeKind::door);
  l.narrow("J2", "x", 4.0);
  l.narrow("x", "DOOR1", 1.5);
  const auto traps = find_layout_traps(l.layout());
  const auto found = of_kind(traps, LayoutTrapKind::dead_end_bay);
  ASSERT_EQ(found.size(), 1u) << listed(traps);
  EXPECT_EQ(found[0].node, l.at("DOOR1"));
  EXPECT_NE(found[0].message.find("door 'DOOR1' is the dead end of a one-lane cul-de-sac of 2 nodes (5.5 m) "
                                  "from junction 'J2'"),
            std::string::npos)
      << found[0].message;
}

TEST(LayoutTraps, FindsARackInADeadEndAisleThatEndsInAWaypoint) {
  TrapLayout l;
  l.node("R1", NodeKind::rack);
  l.node("wall");
  l.narrow("J3", "R1");
  l.narrow("R1", "wall");
  const auto found = of_kind(find_layout_traps(l.layout()), LayoutTrapKind::dead_end_bay);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].node, l.at("wall"));
  EXPECT_NE(found[0].message.find("at rack 'R1'"), std::string::npos) << found[0].message;
}

TEST(LayoutTraps, ASingleBayOffAJunctionIsNoTrap) {
  TrapLayout l;
  l.node("DOOR1", NodeKind::door);
  l.node("H1", NodeKind::halt);
  l.narrow("J2", "DOOR1", 4.0);
  l.narrow("J3", "H1", 1.5);
  const auto traps = find_layout_traps(l.layout());
  EXPECT_TRUE(traps.empty()) << listed(traps);
}

TEST(LayoutTraps, ACulDeSacOfWaypointsOnlyIsNoTrap) {
  TrapLayout l;
  l.node("a");
  l.node("b");
  l.narrow("J2", "a");
  l.narrow("a", "b");
  EXPECT_TRUE(of_kind(find_layout_traps(l.layout()), LayoutTrapKind::dead_end_bay).empty());
}

TEST(LayoutTraps, ABayBehindAWideAisleIsASingleBay) {
  TrapLayout l;
  l.node("w");
  l.node("H1", NodeKind::halt);
  l.wide("J2", "w", 5.0);
  l.narrow("w", "H1");
  EXPECT_TRUE(of_kind(find_layout_traps(l.layout()), LayoutTrapKind::dead_end_bay).empty());
}

TEST(LayoutTraps, ReportsAOneLaneLineWithNoJunctionOnce) {
  Layout line;
  for (const char* id : {"PARK1", "m", "DOOR1"}) {
    line.add_node(Node{id, id[0] == 'P' ? NodeKind::park : id[0] == 'D' ? NodeKind::door : NodeKind::waypoint,
                       {0, 0}, {}});
  }
  line.add_aisle(Aisle{0, 1, 2.0, AisleDirection::both, kNoSpeedLimit, 1});
  line.add_aisle(Aisle{1, 2, 2.0, AisleDirection::both, kNoSpeedLimit, 1});
  const auto found = of_kind(find_layout_traps(line), LayoutTrapKind::dead_end_bay);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].node, 0u);
  EXPECT_NE(found[0].message.find("form a line with no junction"), std::string::npos) << found[0].message;
}

// J2 and J3 joined by a second way: a run of `aisles` one-lane aisles of 5 m.
std::vector<AisleIndex> add_run(TrapLayout& l, int aisles, NodeKind inner = NodeKind::waypoint) {
  std::vector<AisleIndex> run;
  std::string previous = "J2";
  for (int i = 1; i < aisles; ++i) {
    const std::string id = "n" + std::to_string(i);
    l.node(id, inner);
    run.push_back(l.narrow(previous, id, 5.0));
    previous = id;
  }
  run.push_back(l.narrow(previous, "J3", 5.0));
  return run;
}

TEST(LayoutTraps, FindsALongNarrowTwoWayRunWithoutPassingPlace) {
  TrapLayout l;
  const auto run = add_run(l, 5);  // 25 m
  const auto traps = find_layout_traps(l.layout());
  const auto found = of_kind(traps, LayoutTrapKind::narrow_run);
  ASSERT_EQ(found.size(), 1u) << listed(traps);
  EXPECT_EQ(found[0].aisle, run.front());
  EXPECT_EQ(found[0].node, kNoNode);
  EXPECT_NE(found[0].message.find("run of 5 aisles (25 m) from 'J2' to 'J3' has no passing place over 20 m"),
            std::string::npos)
      << found[0].message;
}

TEST(LayoutTraps, ANarrowRunUpToTheThresholdIsNoTrap) {
  TrapLayout l;
  add_run(l, 4);  // 20 m: not longer than the threshold
  EXPECT_TRUE(of_kind(find_layout_traps(l.layout()), LayoutTrapKind::narrow_run).empty());
  EXPECT_EQ(of_kind(find_layout_traps(l.layout(), LayoutTrapConfig{15.0}), LayoutTrapKind::narrow_run).size(), 1u);
}

TEST(LayoutTraps, AHaltPocketBesideTheRunIsAPassingPlace) {
  TrapLayout l;
  add_run(l, 5);
  l.node("H1", NodeKind::halt);
  l.narrow("n2", "H1", 1.5);  // splits the run into 10 m and 15 m
  const auto traps = find_layout_traps(l.layout());
  EXPECT_TRUE(traps.empty()) << listed(traps);
}

TEST(LayoutTraps, AHaltOnTheRunItselfIsNoPassingPlace) {
  TrapLayout l;
  add_run(l, 5, NodeKind::halt);  // an AGV standing at an inline halt still fills the lane
  EXPECT_EQ(of_kind(find_layout_traps(l.layout()), LayoutTrapKind::narrow_run).size(), 1u);
}

TEST(LayoutTraps, AOneWayNarrowRunIsNoTrap) {
  TrapLayout l;
  std::string previous = "J2";
  for (int i = 1; i < 6; ++i) {
    const std::string id = "n" + std::to_string(i);
    l.node(id);
    l.one_way(previous, id, 5.0);
    previous = id;
  }
  l.one_way(previous, "J3", 5.0);
  EXPECT_TRUE(of_kind(find_layout_traps(l.layout()), LayoutTrapKind::narrow_run).empty());
}

TEST(LayoutTraps, FindsOneWaySpurIntoACharger) {
  TrapLayout l;
  l.node("s");
  l.node("CHG1", NodeKind::charger);
  l.one_way("J3", "s");
  l.one_way("s", "CHG1");
  const auto traps = find_layout_traps(l.layout());
  const auto found = of_kind(traps, LayoutTrapKind::park_or_charger_spur);
  ASSERT_EQ(found.size(), 1u) << listed(traps);
  EXPECT_EQ(found[0].node, l.at("CHG1"));
  EXPECT_NE(found[0].message.find("charger 'CHG1' is on a one-way spur in"), std::string::npos) << found[0].message;
  // The spur's nodes cannot get home either.
  EXPECT_EQ(of_kind(traps, LayoutTrapKind::no_park_or_charger).size(), 2u) << listed(traps);
}

TEST(LayoutTraps, FindsAParkSpotOnAOneWaySpurOut) {
  TrapLayout l;
  l.node("PARK2", NodeKind::park);
  l.one_way("PARK2", "J4");
  const auto found = of_kind(find_layout_traps(l.layout()), LayoutTrapKind::park_or_charger_spur);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].node, l.at("PARK2"));
  EXPECT_NE(found[0].message.find("one-way spur out"), std::string::npos) << found[0].message;
}

TEST(LayoutTraps, FindsAChargerThatIsTheOnlyWayThroughAOneWayLoop) {
  TrapLayout l;
  l.node("a");
  l.node("CHG1", NodeKind::charger);
  l.node("b");
  l.one_way("J2", "a");
  l.one_way("a", "CHG1");
  l.one_way("CHG1", "b");
  l.one_way("b", "J3");
  l.node("R1", NodeKind::rack);
  l.narrow("b", "R1");  // only reached through the charger
  const auto found = of_kind(find_layout_traps(l.layout()), LayoutTrapKind::park_or_charger_spur);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].node, l.at("CHG1"));
  EXPECT_NE(found[0].message.find("charger 'CHG1' is the only way from 'a' to 'b'"), std::string::npos)
      << found[0].message;
}

TEST(LayoutTraps, AChargerLoopBesideTheMainAisleIsNoTrap) {
  TrapLayout l;
  l.node("CHG1", NodeKind::charger);
  l.one_way("J2", "CHG1");
  l.one_way("CHG1", "J3");  // J2 -> J3 also runs along the loop
  const auto traps = find_layout_traps(l.layout());
  EXPECT_TRUE(traps.empty()) << listed(traps);
}

TEST(LayoutTraps, ThePaperWarehouseHasNone) {
  const auto layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  const auto traps = find_layout_traps(layout);
  EXPECT_TRUE(traps.empty()) << listed(traps);
}

TEST(LayoutTraps, AGeneratedWarehouseForAHundredAgvsHasNone) {
  const auto layout = make_grid_warehouse(grid_warehouse_for_fleet(100));
  const auto traps = find_layout_traps(layout);
  EXPECT_TRUE(traps.empty()) << listed(traps);
}

TEST(LayoutTraps, TheDefaultGridWarehouseWithTwoWayAislesHasNone) {
  const auto layout = make_grid_warehouse(GridWarehouseConfig{});
  const auto traps = find_layout_traps(layout);
  EXPECT_TRUE(traps.empty()) << listed(traps);
}

TEST(LayoutTraps, KindsHaveTheirCommandLineNames) {
  EXPECT_EQ(to_string(LayoutTrapKind::no_park_or_charger), "no-park-or-charger");
  EXPECT_EQ(to_string(LayoutTrapKind::dead_end_bay), "dead-end-bay");
  EXPECT_EQ(to_string(LayoutTrapKind::narrow_run), "narrow-run");
  EXPECT_EQ(to_string(LayoutTrapKind::park_or_charger_spur), "park-or-charger-spur");
}

}  // namespace
}  // namespace agvsim
