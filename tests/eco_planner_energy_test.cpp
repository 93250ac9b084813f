// Specification of the planner's energy objective (PlanRequest::energy), the
// cost `eco` plans with: a plan costs the energy the engine books for it, the
// cheapest plan of one AGV is the exhaustive optimum over its routes, and it
// waits instead of detouring exactly when waiting costs less.
#include "agvsim/policies/safe_interval_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace agvsim {
namespace {

constexpr double kEast = 0.0;

NodeIndex add(Layout& layout, const std::string& id, double x_m, double y_m) {
  return layout.add_node(Node{id, NodeKind::waypoint, Point{x_m, y_m}, {}});
}

void join(Layout& layout, NodeIndex a, NodeIndex b) {
  Aisle aisle;
  aisle.from = a;
  aisle.to = b;
  aisle.length_m = distance_m(layout.node(a).position, layout.node(b).position);
  aisle.lanes = 2;
  layout.add_aisle(aisle);
}

// The energy the engine books for one move (core/src/simulation_moves.cpp):
// the turn on the spot, then the drive at cruise speed.
double move_j(const Maneuver& m, const MotionConfig& motion, const EnergyModel& energy, double payload_kg) {
  const double turn_j =
      std::abs(m.turn_rad) > 0.0 ? energy.turn_j(m.turn_rad, motion.max_turn_rate_radps, payload_kg) : 0.0;
  return turn_j + energy.drive_j(m.arc.length_m, cruise_speed_mps(motion, m.arc, m.reverse), payload_kg,
                                 motion.acceleration_mps2 > 0.0);
}

// The energy of driving a node sequence without waiting.
double route_j(const Layout& layout, const MotionConfig& motion, const EnergyModel& energy,
               double heading_rad, const std::vector<NodeIndex>& nodes, double payload_kg) {
  double total_j = 0.0;
  for (std::size_t k = 0; k + 1 < nodes.size(); ++k) {
    const auto m = maneuver_to(layout, nodes[k], heading_rad, nodes[k + 1]);
    EXPECT_TRUE(m.has_value());
    if (!m) return kForever_s;
    total_j += move_j(*m, motion, energy, payload_kg);
    heading_rad = m->new_heading_rad;
  }
  return total_j;
}

// Exhaustive optimum in an empty table: every walk of at most max_moves moves
// that reaches the goal without passing it (waiting there only adds the
// stationary power, so it is never part of an optimum with nothing to avoid).
double exhaustive_optimum_j(const Layout& layout, const MotionConfig& motion, const EnergyModel& energy,
                            NodeIndex start, double heading_rad, NodeIndex goal, double payload_kg,
                            std::size_t max_moves) {
  double best_j = kForever_s;
  const std::function<void(NodeIndex, double, double, std::size_t)> walk =
      [&](NodeIndex at, double heading, double so_far_j, std::size_t moves) {
        if (so_far_j >= best_j) return;
        if (at == goal) {
          best_j = so_far_j;
          return;
        }
        if (moves == max_moves) return;
        for (const Arc& arc : layout.arcs_from(at)) {
          const auto m = maneuver_to(layout, at, heading, arc.to);
          if (!m) continue;
          walk(arc.to, m->new_heading_rad, so_far_j + move_j(*m, motion, energy, payload_kg), moves + 1);
        }
      };
  walk(start, heading_rad, 0.0, 0);
  return best_j;
}

// A 3 x 3 grid, 3 m apart, with some links dropped and some diagonals added
// (drawn from `seed`), so that short routes with many turns compete with
// longer straight ones.
Layout random_grid(std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::bernoulli_distribution keep(0.8);
  std::bernoulli_distribution diagonal(0.3);
  Layout layout;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) add(layout, "g" + std::to_string(x) + std::to_string(y), 3.0 * x, 3.0 * y);
  }
  const auto id = [](int x, int y) { return static_cast<NodeIndex>(3 * x + y); };
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      if (x + 1 < 3 && keep(random)) join(layout, id(x, y), id(x + 1, y));
      if (y + 1 < 3 && keep(random)) join(layout, id(x, y), id(x, y + 1));
      if (x + 1 < 3 && y + 1 < 3 && diagonal(random)) join(layout, id(x, y), id(x + 1, y + 1));
    }
  }
  return layout;
}

void expect_one_agv_plans_are_exhaustive_optima(const MotionConfig& motion, const EnergyModel& energy,
                                                double payload_kg) {
  std::size_t compared = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Layout layout = random_grid(seed);
    SafeIntervalPlanner planner(layout, motion);
    const ReservationTable empty(layout);
    for (NodeIndex start = 0; start < layout.node_count(); ++start) {
      for (NodeIndex goal = 0; goal < layout.node_count(); ++goal) {
        if (start == goal) continue;
        for (const double heading : {kEast, std::numbers::pi / 2, 3 * std::numbers::pi / 4}) {
          const double optimum_j =
              exhaustive_optimum_j(layout, motion, energy, start, heading, goal, payload_kg, 8);
          PlanRequest request{0, start, heading, 0.0, goal};
          request.energy = PlanEnergy{energy, payload_kg, 0.0};
          const auto plan = planner.plan(request, empty);
          ASSERT_EQ(plan.has_value(), optimum_j < kForever_s) << "seed " << seed;
          if (!plan) continue;
          EXPECT_NEAR(plan->cost_j, optimum_j, 1e-6) << "seed " << seed << " " << start << " -> " << goal;
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 100u);
}

TEST(PlanEnergy, OneAgvPlanIsTheExhaustiveOptimumUnderThePapersModel) {
  expect_one_agv_plans_are_exhaustive_optima(MotionConfig{}, EnergyModel{}, 0.0);
}

TEST(PlanEnergy, OneAgvPlanIsTheExhaustiveOptimumUnderThePhysicalModelWithPayload) {
  EnergyConfig config;
  config.preset = EnergyPreset::physical;
  MotionConfig motion;
  motion.acceleration_mps2 = 0.5;
  motion.max_reverse_speed_mps = 0.5;
  expect_one_agv_plans_are_exhaustive_optima(motion, EnergyModel(config), 150.0);
}

TEST(PlanEnergy, PlanCostIsTheRoutesEnergyPlusStandingWhileItWaits) {
  Layout layout;
  const NodeIndex s = add(layout, "s", 0, 0);
  const NodeIndex a = add(layout, "a", 3, 0);
  const NodeIndex g = add(layout, "g", 3, 4);
  join(layout, s, a);
  join(layout, a, g);
  const MotionConfig motion;
  const EnergyModel energy;
  SafeIntervalPlanner planner(layout, motion);
  ReservationTable table(layout);
  ASSERT_TRUE(table.reserve_node(1, a, {0.0, 20.0}));  // another AGV stands at a until 20 s

  PlanRequest request{0, s, kEast, 0.0, g};
  request.energy = PlanEnergy{energy, 0.0, 0.0};
  const auto plan = planner.plan(request, table);
  ASSERT_TRUE(plan.has_value());
  const double wait_s = plan->steps.front().depart_s - 0.0;
  EXPECT_GE(wait_s, 20.0);
  EXPECT_NEAR(plan->cost_j, route_j(layout, motion, energy, kEast, {s, a, g}, 0.0) + energy.stationary_j(wait_s),
              1e-6);

  // A time weight adds its price for every second until the arrival.
  request.energy->time_weight_j_per_s = 5.0;
  const auto weighted = planner.plan(request, table);
  ASSERT_TRUE(weighted.has_value());
  EXPECT_NEAR(weighted->cost_j, plan->cost_j + 5.0 * plan->arrival_s(), 1e-6);
}

// s -> a -> g is 6 m straight east; the detour s -> b -> c -> g goes round
// a, 6 m longer with three quarter turns. Another AGV holds a for block_s.
struct WaitOrDetour {
  Layout layout;
  NodeIndex s, a, g, b, c;
  WaitOrDetour() {
    s = add(layout, "s", 0, 0);
    a = add(layout, "a", 3, 0);
    g = add(layout, "g", 6, 0);
    b = add(layout, "b", 0, 3);
    c = add(layout, "c", 6, 3);
    join(layout, s, a);
    join(layout, a, g);
    join(layout, s, b);
    join(layout, b, c);
    join(layout, c, g);
  }
  std::optional<TimedPlan> plan(double block_s, const MotionConfig& motion, const EnergyModel& energy,
                                double payload_kg) {
    SafeIntervalPlanner planner(layout, motion);
    ReservationTable table(layout);
    EXPECT_TRUE(table.reserve_node(1, a, {0.0, block_s}));
    PlanRequest request{0, s, kEast, 0.0, g};
    request.energy = PlanEnergy{energy, payload_kg, 0.0};
    return planner.plan(request, table);
  }
};

void expect_waits_exactly_when_cheaper(const MotionConfig& motion, const EnergyModel& energy, double payload_kg) {
  WaitOrDetour w;
  const double margin_s = SafeIntervalConfig{}.safety_margin_s;
  const double direct_j = route_j(w.layout, motion, energy, kEast, {w.s, w.a, w.g}, payload_kg);
  const double detour_j = route_j(w.layout, motion, energy, kEast, {w.s, w.b, w.c, w.g}, payload_kg);
  ASSERT_GT(detour_j, direct_j);
  // Waiting for a block of T s stands T plus the margin at s, at P_stop.
  const double break_even_s = (detour_j - direct_j) / energy.stationary_power_w() - margin_s;
  for (const double factor : {0.9, 1.1}) {
    const double block_s = factor * break_even_s;
    const auto plan = w.plan(block_s, motion, energy, payload_kg);
    ASSERT_TRUE(plan.has_value());
    const double wait_j = direct_j + energy.stationary_j(block_s + margin_s);
    const bool waits = wait_j < detour_j;
    EXPECT_EQ(waits, factor < 1.0);
    const bool through_a = std::any_of(plan->steps.begin(), plan->steps.end(),
                                       [&](const PlanStep& st) { return st.node == w.a; });
    EXPECT_EQ(through_a, waits) << "block " << block_s << " s";
    EXPECT_NEAR(plan->cost_j, std::min(wait_j, detour_j), 1e-6);
  }
}

TEST(PlanEnergy, WaitsWhenStandingCostsLessThanTheDetourAndDetoursOtherwise) {
  expect_waits_exactly_when_cheaper(MotionConfig{}, EnergyModel{}, 0.0);
}

TEST(PlanEnergy, WaitOrDetourFollowsThePhysicalModelsPayload) {
  EnergyConfig config;
  config.preset = EnergyPreset::physical;
  // Empty and heavily loaded: the detour's rolling and scrub energy grow
  // with the payload, standing (the auxiliary draw) does not.
  expect_waits_exactly_when_cheaper(MotionConfig{}, EnergyModel(config), 0.0);
  expect_waits_exactly_when_cheaper(MotionConfig{}, EnergyModel(config), 300.0);
}

TEST(PlanEnergy, WithoutAnEnergyRequestPlansKeepTheirTimeCost) {
  // reserve's searches are untouched: no energy, no cost_j.
  WaitOrDetour w;
  SafeIntervalPlanner planner(w.layout, MotionConfig{});
  const ReservationTable empty(w.layout);
  const auto plan = planner.plan({0, w.s, kEast, 0.0, w.g}, empty);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->cost_j, 0.0);
  EXPECT_EQ(plan->steps.size(), 3u);
}

}  // namespace
}  // namespace agvsim
