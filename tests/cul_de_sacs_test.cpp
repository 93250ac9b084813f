// Cul-de-sacs (cul_de_sacs.hpp): which nodes lie in one and where its mouth is.
#include "agvsim/graph/cul_de_sacs.hpp"
#include "agvsim/graph/grid_warehouse.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace agvsim {
namespace {

class SacLayout {
 public:
  NodeIndex node(const std::string& id, NodeKind kind = NodeKind::waypoint) {
    return layout.add_node(Node{id, kind, Point{0.0, 0.0}, {}});
  }
  void join(const std::string& a, const std::string& b, AisleDirection direction = AisleDirection::both,
            int lanes = 1) {
    layout.add_aisle(Aisle{at(a), at(b), 2.0, direction, kNoSpeedLimit, lanes});
  }
  NodeIndex at(const std::string& id) const { return *layout.find(id); }
  // A one-way loop J1 -> J2 -> J3 -> J1.
  SacLayout() {
    for (const char* id : {"J1", "J2", "J3"}) node(id);
    join("J1", "J2", AisleDirection::forward, 2);
    join("J2", "J3", AisleDirection::forward, 2);
    join("J3", "J1", AisleDirection::forward, 2);
  }
  Layout layout;
};

TEST(CulDeSacs, ABayOffTheLoopIsACulDeSacOfOneNodeWithTheJunctionAsMouth) {
  SacLayout s;
  s.node("DOOR", NodeKind::door);
  s.join("J2", "DOOR");
  const CulDeSacs sacs = find_cul_de_sacs(s.layout);
  ASSERT_EQ(sacs.all.size(), 1u);
  EXPECT_EQ(sacs.all[0].nodes, std::vector<NodeIndex>{s.at("DOOR")});
  EXPECT_EQ(sacs.all[0].mouth, s.at("J2"));
  EXPECT_EQ(sacs.containing(s.at("DOOR")), &sacs.all[0]);
  EXPECT_EQ(sacs.containing(s.at("J2")), nullptr) << "the mouth is outside";
}

TEST(CulDeSacs, AChainRunsFromTheDeadEndToTheFirstJunctionWhateverTheLanes) {
  SacLayout s;
  for (const char* id : {"a", "b", "c"}) s.node(id);
  s.join("J1", "a", AisleDirection::both, 2);  // two lanes: still one AGV per node
  s.join("a", "b");
  s.join("b", "c");
  const CulDeSacs sacs = find_cul_de_sacs(s.layout);
  ASSERT_EQ(sacs.all.size(), 1u);
  EXPECT_EQ(sacs.all[0].nodes, (std::vector<NodeIndex>{s.at("c"), s.at("b"), s.at("a")}));
  EXPECT_EQ(sacs.all[0].mouth, s.at("J1"));
}

TEST(CulDeSacs, ADeadEndReachedOneWayOnlyIsNone) {
  SacLayout s;
  s.node("trap");
  s.join("J3", "trap", AisleDirection::forward);
  EXPECT_TRUE(find_cul_de_sacs(s.layout).all.empty());
}

TEST(CulDeSacs, ALineWithoutAJunctionHasNoMouthAndIsNone) {
  Layout line;
  for (const char* id : {"x", "y", "z"}) line.add_node(Node{id, NodeKind::waypoint, Point{}, {}});
  line.add_aisle(Aisle{0, 1, 1.0, AisleDirection::both, kNoSpeedLimit, 1});
  line.add_aisle(Aisle{1, 2, 1.0, AisleDirection::both, kNoSpeedLimit, 1});
  EXPECT_TRUE(find_cul_de_sacs(line).all.empty());
}

TEST(CulDeSacs, EveryDoorOfTheGeneratedWarehouseIsABayOnTheSouthAisle) {
  const Layout layout = make_grid_warehouse(GridWarehouseConfig{});
  const CulDeSacs sacs = find_cul_de_sacs(layout);
  const auto doors = layout.nodes_of_kind(NodeKind::door);
  ASSERT_FALSE(doors.empty());
  for (NodeIndex d : doors) {
    const CulDeSac* sac = sacs.containing(d);
    ASSERT_NE(sac, nullptr) << layout.node(d).id;
    EXPECT_EQ(sac->nodes.size(), 1u);
    EXPECT_EQ(layout.node(sac->mouth).id.rfind("south-", 0), 0u) << layout.node(sac->mouth).id;
  }
}

}  // namespace
}  // namespace agvsim
