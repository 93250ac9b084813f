// The deadlock resolver on frozen worlds: each kind of move it makes, whom it
// moves, and when it says a cycle cannot be resolved.
#include "support/scenario_builder.hpp"

#include "agvsim/core/deadlock.hpp"

#include <gtest/gtest.h>

#include <map>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

constexpr double kEast = 0.0;
constexpr double kWest = 3.141592653589793;

// A world frozen where the test puts it: a node holds the AGV put there, a
// move is granted into a free node, every lane is open.
class FrozenWorld final : public WorldView {
 public:
  explicit FrozenWorld(const Layout& layout) : layout_(&layout) {}
  const Layout& layout() const override { return *layout_; }
  const MotionConfig& motion() const override { return motion_; }
  const EnergyModel& energy() const override { return energy_; }
  double now_s() const override { return now; }
  std::size_t agv_count() const override { return agvs.size(); }
  AgvSnapshot agv(std::size_t index) const override { return agvs.at(index); }
  std::optional<std::size_t> node_holder(NodeIndex node) const override {
    const auto it = holders.find(node);
    if (it == holders.end()) return std::nullopt;
    return it->second;
  }
  bool can_move(std::size_t agv, NodeIndex to) const override {
    const auto h = node_holder(to);
    return layout_->arc_between(agvs.at(agv).node, to) && (!h || *h == agv);
  }
  bool lane_open(std::size_t agv, NodeIndex to) const override {
    return layout_->arc_between(agvs.at(agv).node, to).has_value();
  }

  void put(std::size_t index, NodeIndex node, AgvActivity activity, double heading_rad,
           NodeIndex goal = kNoNode, NodeIndex waiting_to = kNoNode) {
    if (agvs.size() <= index) agvs.resize(index + 1);
    agvs[index] = AgvSnapshot{node, kNoNode, heading_rad, activity, TaskPhase::loaded, goal, waiting_to};
    holders[node] = index;
  }

  double now = 0.0;
  std::vector<AgvSnapshot> agvs;
  std::map<NodeIndex, std::size_t> holders;

 private:
  const Layout* layout_;
  MotionConfig motion_;
  EnergyModel energy_;
};

// A one-lane corridor w0 .. w<n-1>, 1.5 m apart, west to east.
ScenarioBuilder corridor(int n) {
  ScenarioBuilder s;
  for (int i = 0; i < n; ++i) s.node("w" + std::to_string(i), 1.5 * i, 0.0);
  for (int i = 0; i + 1 < n; ++i) s.edge("w" + std::to_string(i), "w" + std::to_string(i + 1));
  return s;
}

// AGV 1 at w<a> heading east for the far east end, AGV 2 at w<a+1> heading
// west for w0: each waits for the other's node.
void head_on(FrozenWorld& world, const ScenarioBuilder& s, int a, int n) {
  const auto w = [&](int i) { return s.at("w" + std::to_string(i)); };
  world.put(0, w(a), AgvActivity::waiting, kEast, w(n - 1), w(a + 1));
  world.put(1, w(a + 1), AgvActivity::waiting, kWest, w(0), w(a));
}

TEST(ClearingResolver, BacksTheLowerPriorityAgvIntoTheNearestHaltBay) {
  ScenarioBuilder s = corridor(6);
  s.node("h", 6.0, 1.5, NodeKind::halt).edge("w4", "h");
  FrozenWorld world(s.layout);
  head_on(world, s, 1, 6);
  ClearingResolver resolver;
  const auto answer = resolver.resolve({0, 1}, world);
  ASSERT_TRUE(answer.resolution) << answer.why;
  const Resolution& r = *answer.resolution;
  EXPECT_EQ(r.kind, ResolutionKind::back_off);
  ASSERT_EQ(r.moves.size(), 1u);
  EXPECT_EQ(r.mover(), 1u) << "AGV 2 is nearer to the bay (4.5 m), and AGV 1 has no room behind it";
  EXPECT_EQ(r.moves[0].path.back(), s.at("h"));
  EXPECT_NE(r.why.find("halt h"), std::string::npos) << r.why;
}

TEST(ClearingResolver, MovesTheAgvWithFewerMetresToClearWhateverItsPriority) {
  // The bay is behind AGV 1 this time: AGV 1 (higher priority) yields, since
  // AGV 2 would have to drive 6 m farther.
  ScenarioBuilder s = corridor(8);
  s.node("h", 0.0, 1.5, NodeKind::halt).edge("w0", "h");
  s.node("far", 10.5, 1.5, NodeKind::halt).edge("w7", "far");
  FrozenWorld world(s.layout);
  const auto w = [&](int i) { return s.at("w" + std::to_string(i)); };
  world.put(0, w(1), AgvActivity::waiting, kEast, w(7), w(2));
  world.put(1, w(2), AgvActivity::waiting, kWest, w(0), w(1));
  // AGV 2 is bound for w0, so the bay h (off w0) is off its way: AGV 1 can stand there.
  ClearingResolver resolver;
  const auto answer = resolver.resolve({0, 1}, world);
  ASSERT_TRUE(answer.resolution) << answer.why;
  EXPECT_EQ(answer.resolution->mover(), 0u);
  EXPECT_EQ(answer.resolution->moves.back().path.back(), s.at("h"));
}

TEST(ClearingResolver, PushesTheAgvsBehindTheMoverOutOfTheWayFirst) {
  // AGV 2 and AGV 3 follow each other west; AGV 1 comes east from a dead
  // end. The only refuges are two halt bays at the east end, behind AGV 3.
  ScenarioBuilder s = corridor(7);
  s.node("h1", 9.0, 1.5, NodeKind::halt).edge("w6", "h1");
  s.node("h2", 9.0, -1.5, NodeKind::halt).edge("w6", "h2");
  FrozenWorld world(s.layout);
  const auto w = [&](int i) { return s.at("w" + std::to_string(i)); };
  world.put(0, w(1), AgvActivity::waiting, kEast, w(6), w(2));
  world.put(1, w(2), AgvActivity::waiting, kWest, w(0), w(1));
  world.put(2, w(3), AgvActivity::waiting, kWest, w(0), w(2));
  ClearingResolver resolver;
  const auto answer = resolver.resolve({0, 1}, world);
  ASSERT_TRUE(answer.resolution) << answer.why;
  const Resolution& r = *answer.resolution;
  ASSERT_EQ(r.moves.size(), 2u) << r.why;
  EXPECT_EQ(r.moves[0].agv, 2u) << "AGV 3 clears the way first";
  EXPECT_EQ(r.mover(), 1u);
  EXPECT_NE(r.moves[0].path.back(), r.moves[1].path.back());
  for (const ClearingMove& m : r.moves) {
    const NodeKind kind = s.layout.node(m.path.back()).kind;
    EXPECT_EQ(kind, NodeKind::halt) << "each ends in a bay";
  }
  EXPECT_NE(r.why.find("AGV 3 clears the way"), std::string::npos) << r.why;
}

TEST(ClearingResolver, RotatesACycleWhenEveryAgvCanMoveOnAtOnce) {
  // Four AGVs on the four corners of a block, each waiting for the next corner.
  ScenarioBuilder s;
  s.node("a", 0, 0).node("b", 3, 0).node("c", 3, 3).node("d", 0, 3);
  s.edge("a", "b").edge("b", "c").edge("c", "d").edge("d", "a");
  FrozenWorld world(s.layout);
  const double north = kWest / 2;
  world.put(0, s.at("a"), AgvActivity::waiting, kEast, s.at("c"), s.at("b"));
  world.put(1, s.at("b"), AgvActivity::waiting, north, s.at("d"), s.at("c"));
  world.put(2, s.at("c"), AgvActivity::waiting, kWest, s.at("a"), s.at("d"));
  world.put(3, s.at("d"), AgvActivity::waiting, -north, s.at("b"), s.at("a"));
  ClearingResolver resolver;
  const auto answer = resolver.resolve({0, 1, 2, 3}, world);
  ASSERT_TRUE(answer.resolution) << answer.why;
  EXPECT_EQ(answer.resolution->kind, ResolutionKind::rotate);
  ASSERT_EQ(answer.resolution->moves.size(), 4u);
  EXPECT_EQ(answer.resolution->moves[0].path, std::vector<NodeIndex>{s.at("b")});
}

TEST(ClearingResolver, DoesNotRotateTwoAgvsThroughEachOtherOnOneLane) {
  ScenarioBuilder s = corridor(4);
  FrozenWorld world(s.layout);
  head_on(world, s, 1, 4);
  EXPECT_FALSE(rotation_of({0, 1}, world));
}

TEST(ClearingResolver, ChoosesAnotherRefugeWhenTheSameCycleComesBack) {
  ScenarioBuilder s = corridor(6);
  s.node("h1", 6.0, 1.5, NodeKind::halt).edge("w4", "h1");
  s.node("h2", 7.5, 1.5, NodeKind::halt).edge("w5", "h2");
  FrozenWorld world(s.layout);
  head_on(world, s, 1, 6);
  ClearingResolver resolver;
  const auto first = resolver.resolve({0, 1}, world);
  ASSERT_TRUE(first.resolution);
  world.now = 30.0;
  const auto again = resolver.resolve({1, 0}, world);
  ASSERT_TRUE(again.resolution) << again.why;
  EXPECT_NE(again.resolution->moves.back().path.back(), first.resolution->moves.back().path.back());
  // Long after, the memory has faded: the nearest bay again.
  ClearingResolverConfig config;
  world.now = 30.0 + config.memory_s + 1.0;
  const auto later = resolver.resolve({0, 1}, world);
  ASSERT_TRUE(later.resolution);
  EXPECT_EQ(later.resolution->moves.back().path.back(), first.resolution->moves.back().path.back());
}

TEST(ClearingResolver, CallsACorridorBetweenDeadEndsUnresolvable) {
  // Every node is on one of the two ways: nobody can stand aside.
  ScenarioBuilder s = corridor(4);
  FrozenWorld world(s.layout);
  head_on(world, s, 1, 4);
  ClearingResolver resolver;
  const auto answer = resolver.resolve({0, 1}, world);
  EXPECT_FALSE(answer.resolution);
  EXPECT_TRUE(answer.unresolvable) << answer.why;
}

TEST(ClearingResolver, WaitsWhenTheWayOutIsOnlyTakenForNow) {
  // The bay's access is held by an AGV that is loading there: it will leave.
  ScenarioBuilder s = corridor(6);
  s.node("h", 7.5, 1.5, NodeKind::halt).edge("w5", "h");
  FrozenWorld world(s.layout);
  head_on(world, s, 1, 6);
  world.put(2, s.at("w4"), AgvActivity::servicing, kEast);
  ClearingResolver resolver;
  const auto answer = resolver.resolve({0, 1}, world);
  EXPECT_FALSE(answer.resolution);
  EXPECT_FALSE(answer.unresolvable) << answer.why;
}

TEST(ClearingResolver, NeverPlansThroughAFlatAgv) {
  ScenarioBuilder s = corridor(6);
  s.node("h", 7.5, 1.5, NodeKind::halt).edge("w5", "h");
  FrozenWorld world(s.layout);
  head_on(world, s, 1, 6);
  world.put(2, s.at("w4"), AgvActivity::flat, kEast);
  ClearingResolver resolver;
  const auto answer = resolver.resolve({0, 1}, world);
  EXPECT_FALSE(answer.resolution);
  EXPECT_TRUE(answer.unresolvable) << "a flat battery never moves: " << answer.why;
}

}  // namespace
}  // namespace agvsim
