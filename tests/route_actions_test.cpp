// Route-level actions (route_actions.hpp) against a world the test controls:
// which moves the safety layer grants, who holds which node, the clock.
#include "agvsim/policies/route_actions.hpp"

#include "support/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

constexpr double kPi = std::numbers::pi;
constexpr double kEast = 0.0;

// A world frozen where the test puts it. A move is granted unless the test
// refuses it or another AGV holds the node; node_holder says what `holders` says.
class FakeWorld final : public WorldView {
 public:
  explicit FakeWorld(const Layout& layout) : layout_(&layout) {}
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
    if (refused.contains(to)) return false;
    const auto holder = node_holder(to);
    return !holder || *holder == agv;
  }

  // Puts AGV `index` at `node` (holding it), driving to `to` when given.
  void put(std::size_t index, NodeIndex node, NodeIndex to = kNoNode, NodeIndex goal = kNoNode) {
    if (agvs.size() <= index) agvs.resize(index + 1);
    const AgvActivity activity = to == kNoNode ? AgvActivity::halted : AgvActivity::moving;
    agvs[index] = AgvSnapshot{node, to, 0.0, activity, TaskPhase::to_load, goal};
    holders[node] = index;
  }

  double now = 0.0;
  std::vector<AgvSnapshot> agvs;
  std::map<NodeIndex, std::size_t> holders;
  std::set<NodeIndex> refused;

 private:
  const Layout* layout_;
  MotionConfig motion_;
  EnergyModel energy_;
};

// The decision node A has four ways on to the goal G (a rack 10 m east):
//
//        N ---------------- NE
//        |                   |
//  W --- A -- E ------ F --- G
//        |                   |
//        S ---------------- SE
//
// Facing east at A (turn penalty 1 m per radian): straight on by E costs
// 10 m; by N 14 m and three quarter turns; by S 16 m and three; by the halt
// bay W (a dead end: there and back) 18 m and two half turns. Every aisle is
// one lane wide.
ScenarioBuilder crossing(NodeKind bay_kind = NodeKind::halt) {
  ScenarioBuilder s;
  s.node("A", 0, 0).node("E", 2, 0).node("F", 6, 0).node("G", 10, 0, NodeKind::rack);
  s.node("N", 0, 2).node("NE", 10, 2).node("S", 0, -3).node("SE", 10, -3).node("W", -4, 0, bay_kind);
  s.edge("A", "E").edge("E", "F").edge("F", "G");
  s.edge("A", "N").edge("N", "NE").edge("NE", "G");
  s.edge("A", "S").edge("S", "SE").edge("SE", "G");
  s.edge("A", "W");
  return s;
}

constexpr double kByE = 10.0;
constexpr double kByN = 14.0 + 1.5 * kPi;
constexpr double kByS = 16.0 + 1.5 * kPi;
constexpr double kByW = 18.0 + 2.0 * kPi;

DecisionContext at(const FakeWorld& world, NodeIndex node, double heading_rad, NodeIndex goal,
                   std::size_t agv = 0) {
  DecisionContext ctx;
  ctx.agv = agv;
  ctx.node = node;
  ctx.heading_rad = heading_rad;
  ctx.phase = TaskPhase::to_load;
  ctx.goal = goal;
  ctx.world = &world;
  return ctx;
}

struct Crossing {
  ScenarioBuilder s = crossing();
  FakeWorld world{s.layout};
  RouteActionSpace space{s.layout};
  Crossing() {
    world.put(0, s.at("A"), kNoNode, s.at("G"));
    space.start_run(2);
  }
  RouteChoice choose(double heading_rad = kEast) {
    return space.choose_from(at(world, s.at("A"), heading_rad, s.at("G")));
  }
};

TEST(RouteActions, RouteOneIsTheCheapestFirstArcAndRoutesTwoAndThreeTheNextDistinctOnes) {
  Crossing c;
  const RouteChoice choice = c.choose();
  const RouteOption& r1 = choice.option(RouteAction::route_1);
  const RouteOption& r2 = choice.option(RouteAction::route_2);
  const RouteOption& r3 = choice.option(RouteAction::route_3);
  EXPECT_EQ(r1.next, c.s.at("E"));
  EXPECT_EQ(r2.next, c.s.at("N"));
  EXPECT_EQ(r3.next, c.s.at("S"));
  EXPECT_NEAR(r1.cost_m, kByE, 1e-9);
  EXPECT_NEAR(r2.cost_m, kByN, 1e-9);
  EXPECT_NEAR(r3.cost_m, kByS, 1e-9);
  EXPECT_NEAR(choice.best_cost_m, kByE, 1e-9);
  EXPECT_EQ(r1.extra_m, 0.0);
  EXPECT_NEAR(r2.extra_m, kByN - kByE, 1e-9);
  EXPECT_NEAR(r3.extra_m, kByS - kByE, 1e-9);
  EXPECT_TRUE(r1.valid && r2.valid && r3.valid);
  // Each route's cost is the turn-aware cost to go by its first arc.
  for (const RouteOption* r : {&r1, &r2, &r3}) {
    const Arc arc = *c.s.layout.arc_between(c.s.at("A"), r->next);
    EXPECT_NEAR(r->cost_m, c.space.cost_to_go().cost_via(c.s.at("A"), kEast, arc, c.s.at("G")), 1e-9);
  }
}

TEST(RouteActions, RanksTheRoutesByTheCostFromTheAgvsOwnHeading) {
  // Facing west, going on by E costs a half turn first, by W nothing at A:
  // still E, N, S in that order (W's two half turns become one).
  Crossing c;
  const RouteChoice west = c.choose(kPi);
  EXPECT_EQ(west.option(RouteAction::route_1).next, c.s.at("E"));
  EXPECT_NEAR(west.option(RouteAction::route_1).cost_m, kByE + kPi, 1e-9);
  EXPECT_NEAR(west.option(RouteAction::route_2).cost_m, kByN, 1e-9);
  EXPECT_NEAR(west.option(RouteAction::step_aside).cost_m, kByW - kPi, 1e-9);
}

TEST(RouteActions, AMoveTheSafetyLayerRefusesIsNotValid) {
  Crossing c;
  c.world.refused.insert(c.s.at("N"));
  const RouteChoice choice = c.choose();
  EXPECT_EQ(choice.option(RouteAction::route_2).next, c.s.at("N"));
  EXPECT_FALSE(choice.valid(RouteAction::route_2));
  EXPECT_TRUE(choice.valid(RouteAction::route_1));
  EXPECT_TRUE(choice.valid(RouteAction::route_3));
  // Held by another AGV is refused just the same.
  c.world.put(1, c.s.at("S"));
  EXPECT_FALSE(c.choose().valid(RouteAction::route_3));
}

TEST(RouteActions, NeverOffersAMoveTheSafetyLayerWouldRefuse) {
  const ScenarioBuilder s = crossing();
  const std::vector<NodeIndex> around = {s.at("E"), s.at("N"), s.at("S"), s.at("W"), s.at("F"), s.at("NE")};
  std::mt19937_64 rng(7);
  std::bernoulli_distribution coin(0.4);
  std::size_t offered_moves = 0;
  for (int trial = 0; trial < 300; ++trial) {
    FakeWorld world(s.layout);
    world.put(0, s.at("A"), kNoNode, s.at("G"));
    std::size_t next_agv = 1;
    for (const NodeIndex n : around) {
      if (coin(rng)) world.refused.insert(n);
      if (coin(rng)) world.put(next_agv++, n, coin(rng) ? s.at("A") : kNoNode);
    }
    world.now = 10.0 * trial;
    RouteActionSpace space(s.layout);
    space.start_run(world.agv_count());
    const double heading = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
    const DecisionContext ctx = at(world, s.at("A"), heading, s.at("G"));
    const RouteChoice choice = space.choose_from(ctx);
    ASSERT_TRUE(choice.valid(first_valid(choice)));
    for (int a = 0; a < kRouteActionCount; ++a) {
      const auto action = static_cast<RouteAction>(a);
      if (!choice.valid(action)) continue;
      const Decision d = space.decision(choice, action, ctx);
      if (action == RouteAction::queue) {
        // The one deliberate refusal: it drives at route 1's blocked node.
        EXPECT_FALSE(world.can_move(0, d.next));
        continue;
      }
      if (d.next == kNoNode) {
        EXPECT_EQ(d.action, Action::halt) << to_string(action);
        continue;
      }
      ++offered_moves;
      EXPECT_TRUE(world.can_move(0, d.next)) << to_string(action) << " to " << s.layout.node(d.next).id;
    }
  }
  EXPECT_GT(offered_moves, 300U);
}

TEST(RouteActions, QueueIsValidExactlyWhenRouteOneExistsAndIsRefusedAndDrivesAtRouteOnesNode) {
  const ScenarioBuilder s = crossing();
  const std::vector<NodeIndex> ways = {s.at("E"), s.at("N"), s.at("S"), s.at("W")};
  for (unsigned mask = 0; mask < 16; ++mask) {
    FakeWorld world(s.layout);
    world.put(0, s.at("A"), kNoNode, s.at("G"));
    for (std::size_t k = 0; k < ways.size(); ++k) {
      if ((mask >> k) & 1U) world.refused.insert(ways[k]);
    }
    RouteActionSpace space(s.layout);
    space.start_run(1);
    const DecisionContext ctx = at(world, s.at("A"), kEast, s.at("G"));
    const RouteChoice choice = space.choose_from(ctx);
    const bool route_1_refused = (mask & 1U) != 0;
    EXPECT_EQ(choice.valid(RouteAction::route_1), !route_1_refused) << mask;
    EXPECT_EQ(choice.valid(RouteAction::queue), route_1_refused) << mask;
    if (route_1_refused) {
      const RouteOption& q = choice.option(RouteAction::queue);
      EXPECT_EQ(q.next, choice.option(RouteAction::route_1).next);
      EXPECT_EQ(q.next, s.at("E"));
      EXPECT_EQ(q.cost_m, choice.option(RouteAction::route_1).cost_m);
      EXPECT_EQ(space.decision(choice, RouteAction::queue, ctx).next, s.at("E"));
    }
  }
}

// X -> Y is one-way, Y - Z two-way: from Y (or Z) the goal X cannot be reached.
ScenarioBuilder one_way_trap() {
  ScenarioBuilder s;
  s.node("X", 0, 0).node("Y", 2, 0).node("Z", 4, 0, NodeKind::halt);
  s.edge("X", "Y", 1, AisleDirection::forward).edge("Y", "Z");
  return s;
}

TEST(RouteActions, WithoutAnyRouteToTheGoalThereIsNoRouteAndNoQueueOnlyWaiting) {
  const ScenarioBuilder s = one_way_trap();
  FakeWorld world(s.layout);
  world.put(0, s.at("Y"), kNoNode, s.at("X"));
  RouteActionSpace space(s.layout);
  space.start_run(1);
  const RouteChoice choice = space.choose_from(at(world, s.at("Y"), kEast, s.at("X")));
  EXPECT_EQ(choice.option(RouteAction::route_1).next, kNoNode);
  EXPECT_EQ(choice.best_cost_m, kUnreachable);
  for (const RouteAction a : {RouteAction::route_1, RouteAction::queue, RouteAction::route_2, RouteAction::route_3,
                              RouteAction::step_aside}) {
    EXPECT_FALSE(choice.valid(a)) << to_string(a);
  }
  EXPECT_TRUE(choice.valid(RouteAction::wait_short));
  EXPECT_TRUE(choice.valid(RouteAction::wait_long));
  EXPECT_EQ(first_valid(choice), RouteAction::wait_short);
}

TEST(RouteActions, TimedWaitsAreMaskedAfterMaxTimedWaitAtOneNodeCountedFromTheFirstDecisionThere) {
  Crossing c;
  RouteActionConfig config;
  config.max_timed_wait_s = 30.0;
  RouteActionSpace space(c.s.layout, config);
  space.start_run(1);
  c.world.refused.insert(c.s.at("E"));  // blocked: the AGV would queue or wait
  const auto choose_at = [&](const std::string& node, double now) {
    c.world.now = now;
    return space.choose_from(at(c.world, c.s.at(node), kEast, c.s.at("G")));
  };
  c.world.now = 100.0;  // the clock counts from the first decision, not from 0
  for (const double now : {100.0, 110.0, 129.9}) {
    const RouteChoice choice = choose_at("A", now);
    EXPECT_NEAR(choice.waited_s, now - 100.0, 1e-9);
    EXPECT_TRUE(choice.valid(RouteAction::wait_short)) << now;
    EXPECT_TRUE(choice.valid(RouteAction::wait_long)) << now;
  }
  for (const double now : {130.0, 200.0}) {
    const RouteChoice choice = choose_at("A", now);
    EXPECT_NEAR(choice.waited_s, now - 100.0, 1e-9);
    EXPECT_FALSE(choice.valid(RouteAction::wait_short)) << now;
    EXPECT_FALSE(choice.valid(RouteAction::wait_long)) << now;
    EXPECT_TRUE(choice.valid(RouteAction::queue)) << now;  // so the AGV queues where the resolver sees it
    EXPECT_EQ(first_valid(choice), RouteAction::queue);
  }
  // A decision at another node starts the clock again, and so does coming back.
  EXPECT_EQ(choose_at("N", 201.0).waited_s, 0.0);
  EXPECT_TRUE(choose_at("N", 201.0).valid(RouteAction::wait_short));
  EXPECT_EQ(choose_at("A", 202.0).waited_s, 0.0);
  EXPECT_NEAR(choose_at("A", 205.0).waited_s, 3.0, 1e-9);
  // So does a new run.
  space.start_run(1);
  EXPECT_EQ(choose_at("A", 300.0).waited_s, 0.0);
}

TEST(RouteActions, TimedWaitsStayValidPastTheLimitWhenNothingElseIs) {
  const ScenarioBuilder s = one_way_trap();
  FakeWorld world(s.layout);
  world.put(0, s.at("Y"), kNoNode, s.at("X"));
  RouteActionConfig config;
  config.max_timed_wait_s = 30.0;
  RouteActionSpace space(s.layout, config);
  space.start_run(1);
  space.choose_from(at(world, s.at("Y"), kEast, s.at("X")));
  world.now = 1000.0;
  const RouteChoice choice = space.choose_from(at(world, s.at("Y"), kEast, s.at("X")));
  EXPECT_NEAR(choice.waited_s, 1000.0, 1e-9);
  EXPECT_TRUE(choice.valid(RouteAction::wait_short));
  EXPECT_TRUE(choice.valid(RouteAction::wait_long));
}

TEST(RouteActions, WaitClocksAreKeptPerAgv) {
  Crossing c;
  c.world.put(1, c.s.at("N"), kNoNode, c.s.at("G"));
  c.world.refused.insert(c.s.at("E"));
  c.world.now = 0.0;
  c.space.choose_from(at(c.world, c.s.at("A"), kEast, c.s.at("G"), 0));
  c.world.now = 20.0;
  c.space.choose_from(at(c.world, c.s.at("N"), kEast, c.s.at("G"), 1));
  c.world.now = 25.0;
  EXPECT_NEAR(c.space.choose_from(at(c.world, c.s.at("A"), kEast, c.s.at("G"), 0)).waited_s, 25.0, 1e-9);
  EXPECT_NEAR(c.space.choose_from(at(c.world, c.s.at("N"), kEast, c.s.at("G"), 1)).waited_s, 5.0, 1e-9);
}

TEST(RouteActions, FirstValidIsRouteOneWhenFreeElseQueueWhichIsShortestsBehaviour) {
  Crossing c;
  const DecisionContext ctx = at(c.world, c.s.at("A"), kEast, c.s.at("G"));
  const RouteChoice free = c.space.choose_from(ctx);
  EXPECT_EQ(first_valid(free), RouteAction::route_1);
  EXPECT_EQ(c.space.decision(free, RouteAction::route_1, ctx).next, c.s.at("E"));
  EXPECT_EQ(c.space.decision(free, RouteAction::route_1, ctx).action, Action::forward);

  c.world.refused.insert(c.s.at("E"));
  const RouteChoice blocked = c.space.choose_from(ctx);
  EXPECT_TRUE(blocked.valid(RouteAction::route_2));  // a detour exists, but queueing comes first
  EXPECT_EQ(first_valid(blocked), RouteAction::queue);
  EXPECT_EQ(c.space.decision(blocked, RouteAction::queue, ctx).next, c.s.at("E"));
}

TEST(RouteActions, TimedWaitsHaltUntilNowPlusTheirDuration) {
  Crossing c;
  RouteActionConfig config;
  config.wait_short_s = 1.5;
  config.wait_long_s = 7.0;
  RouteActionSpace space(c.s.layout, config);
  space.start_run(1);
  c.world.now = 42.0;
  const DecisionContext ctx = at(c.world, c.s.at("A"), kEast, c.s.at("G"));
  const RouteChoice choice = space.choose_from(ctx);
  const Decision short_wait = space.decision(choice, RouteAction::wait_short, ctx);
  const Decision long_wait = space.decision(choice, RouteAction::wait_long, ctx);
  EXPECT_EQ(short_wait.action, Action::halt);
  EXPECT_EQ(short_wait.next, kNoNode);
  EXPECT_EQ(short_wait.halt_until_s, 43.5);
  EXPECT_EQ(long_wait.halt_until_s, 49.0);
}

TEST(RouteActions, StepAsidePrefersAFreeHaltOrParkNeighbourOverCheaperOnes) {
  for (const NodeKind bay : {NodeKind::halt, NodeKind::park}) {
    const ScenarioBuilder s = crossing(bay);
    FakeWorld world(s.layout);
    world.put(0, s.at("A"), kNoNode, s.at("G"));
    RouteActionSpace space(s.layout);
    space.start_run(1);
    const DecisionContext ctx = at(world, s.at("A"), kEast, s.at("G"));
    const RouteChoice choice = space.choose_from(ctx);
    const RouteOption& aside = choice.option(RouteAction::step_aside);
    ASSERT_TRUE(aside.valid);
    EXPECT_EQ(aside.next, s.at("W")) << to_string(bay);  // though N and S are cheaper ways on
    EXPECT_NEAR(aside.cost_m, kByW, 1e-9);
    EXPECT_NEAR(aside.extra_m, kByW - kByE, 1e-9);
    EXPECT_EQ(space.decision(choice, RouteAction::step_aside, ctx).next, s.at("W"));

    // The bay taken: the cheapest other free neighbour off route 1.
    world.put(1, s.at("W"));
    EXPECT_EQ(space.choose_from(ctx).option(RouteAction::step_aside).next, s.at("N"));
    world.refused.insert(s.at("N"));
    EXPECT_EQ(space.choose_from(ctx).option(RouteAction::step_aside).next, s.at("S"));
    // Never onto route 1's own next node.
    world.refused.insert(s.at("S"));
    EXPECT_FALSE(space.choose_from(ctx).valid(RouteAction::step_aside));
  }
}

TEST(RouteActions, StepAsidePrefersABranchWhereOthersCanPassOverADeadEndAisle) {
  // As crossing(), W a plain waypoint; S now also leads on to a spur S2 (three ways out).
  ScenarioBuilder s = crossing(NodeKind::waypoint);
  s.node("S2", -3, -3).edge("S", "S2");
  FakeWorld world(s.layout);
  world.put(0, s.at("A"), kNoNode, s.at("G"));
  RouteActionSpace space(s.layout);
  space.start_run(1);
  EXPECT_EQ(space.choose_from(at(world, s.at("A"), kEast, s.at("G"))).option(RouteAction::step_aside).next,
            s.at("S"));
}

TEST(RouteActions, DetectsAgvsAheadAndAnOncomingOneOnAOneLaneAisle) {
  Crossing c;
  const NodeIndex E = c.s.at("E"), F = c.s.at("F"), G = c.s.at("G");
  EXPECT_EQ(c.choose().option(RouteAction::route_1).occupied_ahead, 0);
  EXPECT_TRUE(c.choose().way_clear());

  // AGV 1 on F driving towards E, on the one-lane aisle route 1 takes next.
  c.world.put(1, F, E, c.s.at("A"));
  RouteChoice choice = c.choose();
  EXPECT_TRUE(choice.valid(RouteAction::route_1));  // E itself is still free
  EXPECT_EQ(choice.option(RouteAction::route_1).occupied_ahead, 1);
  EXPECT_TRUE(choice.option(RouteAction::route_1).oncoming);
  EXPECT_FALSE(choice.option(RouteAction::route_2).oncoming);
  EXPECT_EQ(choice.option(RouteAction::route_2).occupied_ahead, 0);
  EXPECT_FALSE(choice.way_clear());

  // Driving away from the AGV, or standing: ahead, not oncoming.
  c.world.put(1, F, G);
  choice = c.choose();
  EXPECT_EQ(choice.option(RouteAction::route_1).occupied_ahead, 1);
  EXPECT_FALSE(choice.option(RouteAction::route_1).oncoming);
  EXPECT_FALSE(choice.way_clear());
  c.world.put(1, F);
  EXPECT_FALSE(c.choose().option(RouteAction::route_1).oncoming);

  // Another AGV on the goal counts too.
  c.world.put(2, G);
  EXPECT_EQ(c.choose().option(RouteAction::route_1).occupied_ahead, 2);
}

TEST(RouteActions, AnOncomingAgvOnATwoLaneAisleIsNotFlagged) {
  ScenarioBuilder s;
  s.node("A", 0, 0).node("E", 2, 0).node("F", 6, 0).node("G", 10, 0, NodeKind::rack);
  s.edge("A", "E", 2).edge("E", "F", 2).edge("F", "G", 2);
  FakeWorld world(s.layout);
  world.put(0, s.at("A"), kNoNode, s.at("G"));
  world.put(1, s.at("F"), s.at("E"));
  RouteActionSpace space(s.layout);
  space.start_run(2);
  const RouteChoice choice = space.choose_from(at(world, s.at("A"), kEast, s.at("G")));
  EXPECT_EQ(choice.option(RouteAction::route_1).occupied_ahead, 1);
  EXPECT_FALSE(choice.option(RouteAction::route_1).oncoming);
}

TEST(RouteActions, LooksAheadLookaheadNodesAlongEachRoute) {
  // Route 2 runs A, N, NE, G: an AGV on NE is its second node.
  const ScenarioBuilder s = crossing();
  for (const std::size_t lookahead : {std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
    FakeWorld world(s.layout);
    world.put(0, s.at("A"), kNoNode, s.at("G"));
    world.put(1, s.at("NE"));
    RouteActionConfig config;
    config.lookahead_nodes = lookahead;
    RouteActionSpace space(s.layout, config);
    space.start_run(2);
    const RouteChoice choice = space.choose_from(at(world, s.at("A"), kEast, s.at("G")));
    EXPECT_EQ(choice.option(RouteAction::route_2).occupied_ahead, lookahead >= 2 ? 1 : 0) << lookahead;
    EXPECT_EQ(choice.option(RouteAction::route_1).occupied_ahead, 0) << lookahead;
  }
}

TEST(RouteActions, CountsTheOtherAgvsWithTheSameGoal) {
  Crossing c;
  c.world.put(1, c.s.at("NE"), kNoNode, c.s.at("G"));
  c.world.put(2, c.s.at("SE"), kNoNode, c.s.at("W"));
  EXPECT_EQ(c.choose().goal_queue, 1);
}

TEST(RouteActions, PriorCostsAreExtraMetresQueuePriorAndTheWaitsSeconds) {
  Crossing c;
  RouteActionConfig config;
  c.world.refused.insert(c.s.at("E"));
  const RouteChoice choice = c.choose();
  const auto prior = route_prior_m(choice, config);
  const auto of = [&](RouteAction a) { return prior[static_cast<std::size_t>(a)]; };
  EXPECT_EQ(of(RouteAction::route_1), 0.0);  // masked: kept finite
  EXPECT_EQ(of(RouteAction::queue), config.queue_prior_m);
  EXPECT_EQ(of(RouteAction::wait_short), config.wait_short_s);
  EXPECT_EQ(of(RouteAction::wait_long), config.wait_long_s);
  EXPECT_NEAR(of(RouteAction::route_2), kByN - kByE, 1e-9);
  EXPECT_NEAR(of(RouteAction::route_3), kByS - kByE, 1e-9);
  EXPECT_NEAR(of(RouteAction::step_aside), kByW - kByE, 1e-9);
  // Untrained, the cheapest prior among the valid actions is queueing.
  EXPECT_LT(of(RouteAction::queue), of(RouteAction::wait_short));
}

TEST(RouteActions, NamesEveryAction) {
  std::set<std::string> names;
  for (int a = 0; a < kRouteActionCount; ++a) names.insert(std::string(to_string(static_cast<RouteAction>(a))));
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kRouteActionCount));
  EXPECT_FALSE(names.contains("?"));
  EXPECT_EQ(to_string(RouteAction::queue), "queue");
}

}  // namespace
}  // namespace agvsim
