// The route-level learners (route_q_learning_policy.hpp, route_maddpg_policy.hpp)
// on the real engine: their semi-MDP target and energy reward, the bootstrap
// of a run cut short, a head-on they learn to pass, the untrained policy
// being `shortest`, and their model files.
//
// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// when Eigen vectorises with -march=native (AGVSIM_NATIVE).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/model_file.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/policies/route_actions.hpp"
#include "agvsim/policies/route_maddpg_policy.hpp"
#include "agvsim/policies/route_q_learning_policy.hpp"
#include "agvsim/policies/route_reward.hpp"
#include "agvsim/policies/shortest_policy.hpp"
#include "agvsim/policies/training.hpp"

#include "support/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using testing::RunOutput;
using testing::ScenarioBuilder;

// --- The semi-MDP target and the energy reward ---------------------------------

ScenarioBuilder two_nodes() {
  ScenarioBuilder s;
  s.node("A", 0, 0).node("B", 4, 0);
  s.edge("A", "B");
  return s;
}

TEST(RouteQLearningTarget, IsRewardPlusPerSecondDiscountToTheDurationTimesTheBestAllowedNextValue) {
  const ScenarioBuilder s = two_nodes();
  RouteQLearningConfig config;  // energy reward, 0.995 per second
  ASSERT_EQ(config.reward.energy.discount_per_s, 0.995);
  const RouteQLearningPolicy policy(s.layout, config);
  const RouteQLearningPolicy::ActionValues next = {1.0, 7.0, 3.0, -2.0, 9.0, 0.5, 4.0};
  // Allowed 0, 2, 3, 6: the best is 4.0 (7 and 9 are masked); 0.995^10 = 0.9511101304.
  EXPECT_NEAR(policy.target(-0.5, 10.0, next, {0, 2, 3, 6}), -0.5 + 0.9511101304 * 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(policy.target(-0.5, 10.0, next, {0, 2, 3, 6}), -0.5 + std::pow(0.995, 10.0) * 4.0);
  // 0.995^120 = 0.54799: a longer decision discounts the future more.
  EXPECT_NEAR(policy.target(2.0, 120.0, next, {1}), 2.0 + 0.54799 * 7.0, 1e-4);
  EXPECT_DOUBLE_EQ(policy.target(2.0, 120.0, next, {1}), 2.0 + std::pow(0.995, 120.0) * 7.0);
  // No time passed: no discount; every action allowed: the best of all.
  EXPECT_DOUBLE_EQ(policy.target(1.0, 0.0, next, {0, 1, 2, 3, 4, 5, 6}), 1.0 + 9.0);
}

TEST(RouteQLearningTarget, PaperRewardDiscountsPerDecisionWhateverItsDuration) {
  const ScenarioBuilder s = two_nodes();
  RouteQLearningConfig config;
  config.reward.kind = RewardKind::paper;
  const RouteQLearningPolicy policy(s.layout, config);
  const RouteQLearningPolicy::ActionValues next = {1.0, 7.0, 3.0, -2.0, 9.0, 0.5, 4.0};
  EXPECT_DOUBLE_EQ(policy.target(-0.5, 1.0, next, {0, 2}), -0.5 + 0.99 * 3.0);
  EXPECT_DOUBLE_EQ(policy.target(-0.5, 250.0, next, {0, 2}), -0.5 + 0.99 * 3.0);
}

TEST(RouteReward, NextValueDiscountIsPerSecondForEnergyAndPerDecisionForPaper) {
  LearnerRewardConfig energy;
  EXPECT_DOUBLE_EQ(next_value_discount(energy, 2.0), 0.995 * 0.995);
  EXPECT_DOUBLE_EQ(next_value_discount(energy, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(next_value_discount(energy, -3.0), 1.0);  // a duration is never negative
  LearnerRewardConfig paper;
  paper.kind = RewardKind::paper;
  EXPECT_EQ(next_value_discount(paper, 37.0), paper.paper_discount_per_decision);
  EXPECT_EQ(next_value_discount(paper, 0.5), 0.99);
}

Transition step(double energy_j) {
  Transition t;
  t.agv = 0;
  t.from = 0;
  t.to = 1;
  t.goal = 1;
  t.energy_j = energy_j;
  t.duration_s = 3.0;
  return t;
}

TEST(RouteReward, EnergyRewardIsMinusTheStepsEnergyInKilojoules) {
  // Paper energy model: 100 W in motion, so one second of driving is 100 J.
  const EnergyModel energy;
  const MotionConfig motion;
  const EnergyRewardConfig config;
  EXPECT_DOUBLE_EQ(energy_reward(config, step(450.0), energy, motion, 0.0), -0.45);
}

TEST(RouteReward, ARefusedMoveCostsRefusalPenaltySecondsOfDrivingOnTopOfItsEnergy) {
  const EnergyModel energy;
  const MotionConfig motion;
  const EnergyRewardConfig config;  // 3 s of driving at 100 W: 300 J
  Transition refused = step(30.0);
  refused.refused = true;
  EXPECT_DOUBLE_EQ(energy_reward(config, refused, energy, motion, 0.0), -(30.0 + 300.0) / 1000.0);
  Transition invalid = step(30.0);
  invalid.invalid = true;  // into a wall: the same
  EXPECT_DOUBLE_EQ(energy_reward(config, invalid, energy, motion, 0.0), -0.33);

  // Physical model, 50 kg on board: a second at 1 m/s is rolling resistance
  // (70 + 50) kg * 9.81 * 0.015 / 0.8 = 22.0725 J plus 25 J of auxiliaries.
  EnergyConfig physical;
  physical.preset = EnergyPreset::physical;
  EXPECT_NEAR(energy_reward(config, refused, EnergyModel(physical), motion, 50.0), -(30.0 + 3 * 47.0725) / 1000.0,
              1e-12);
}

TEST(RouteReward, ReachingTheGoalEarnsTheCompletionBonus) {
  const EnergyModel energy;
  const MotionConfig motion;
  const EnergyRewardConfig config;  // 20 kJ
  Transition arrive = step(1200.0);
  arrive.reached_goal = true;
  EXPECT_DOUBLE_EQ(energy_reward(config, arrive, energy, motion, 0.0), (20000.0 - 1200.0) / 1000.0);
  EXPECT_DOUBLE_EQ(energy_reward(config, arrive, energy, motion, 0.0), 18.8);
  // A refused move never reaches the goal, but both terms add up when they meet.
  arrive.refused = true;
  EXPECT_DOUBLE_EQ(energy_reward(config, arrive, energy, motion, 0.0), (20000.0 - 1200.0 - 300.0) / 1000.0);
  // Smaller units scale the reward: in joules.
  EnergyRewardConfig joules;
  joules.energy_unit_j = 1.0;
  EXPECT_DOUBLE_EQ(energy_reward(joules, step(450.0), energy, motion, 0.0), -450.0);
}

// --- A recording wrapper around a learner, to see the engine's transitions ------

struct DecisionRecord {
  std::size_t agv = 0;
  NodeIndex node = kNoNode;
  NodeIndex refused_to = kNoNode;
  Action action = Action::halt;
  NodeIndex next = kNoNode;
  std::optional<double> halt_until_s;
  double now_s = 0.0;
  friend bool operator==(const DecisionRecord&, const DecisionRecord&) = default;
};

class Recording final : public RoutingPolicy {
 public:
  explicit Recording(RoutingPolicy& inner) : inner_(&inner) {}
  std::string_view name() const override { return inner_->name(); }
  void start_run(const WorldView& world) override {
    world_ = &world;
    transitions.clear();
    decisions.clear();
    if (on_start) on_start(world);
    inner_->start_run(world);
  }
  Decision decide(const DecisionContext& ctx) override {
    if (on_decide) on_decide(ctx);
    const Decision d = inner_->decide(ctx);
    decisions.push_back({ctx.agv, ctx.node, ctx.refused_to, d.action, d.next, d.halt_until_s, ctx.world->now_s()});
    return d;
  }
  void observe(const Transition& t) override {
    Transition copy = t;
    if (force_terminal && copy.episode_done) copy.truncated = false;
    if (before_observe) before_observe(copy, *world_);
    transitions.push_back(copy);
    inner_->observe(copy);
  }
  void end_run(const WorldView& world) override {
    inner_->end_run(world);
    world_ = nullptr;
  }

  bool force_terminal = false;  // tell the learner a cut-short run ended in a terminal state
  std::function<void(const WorldView&)> on_start;
  std::function<void(const DecisionContext&)> on_decide;
  std::function<void(const Transition&, const WorldView&)> before_observe;
  std::vector<Transition> transitions;
  std::vector<DecisionRecord> decisions;

 private:
  RoutingPolicy* inner_;
  const WorldView* world_ = nullptr;
};

std::vector<Transition> of_agv(const std::vector<Transition>& all, std::size_t agv) {
  std::vector<Transition> out;
  for (const Transition& t : all) {
    if (t.agv == agv) out.push_back(t);
  }
  return out;
}

// A park P, a one-lane corridor C1..C8 4 m apart and a rack R at its end; the
// AGV fetches from R and unloads at C1.
ScenarioBuilder corridor() {
  ScenarioBuilder s;
  s.park("P", 0, 0);
  std::string previous = "P";
  for (int i = 1; i <= 8; ++i) {
    const std::string id = "C" + std::to_string(i);
    s.node(id, 4.0 * i, 0).edge(previous, id);
    previous = id;
  }
  s.node("R", 36, 0, NodeKind::rack).edge(previous, "R");
  s.task("R", "C1");
  return s;
}

// Greedy while training and a decision at every node, so two runs of it are
// the same up to what the test changes.
RouteQLearningConfig deterministic_learner() {
  RouteQLearningConfig c;
  c.epsilon_start = 0.0;
  c.epsilon_min = 0.0;
  c.min_visits = 0;
  c.actions.decide_only_when_contested = false;
  return c;
}

SimulationConfig time_limit(double s) {
  SimulationConfig c;
  c.max_sim_time_s = s;
  return c;
}

TEST(RouteLearnerTruncation, TheEngineMarksTheLastTransitionOfARunCutShortTruncated) {
  const ScenarioBuilder s = corridor();
  RouteQLearningPolicy learner(s.layout, deterministic_learner());
  Recording recording(learner);
  const RunOutput out = testing::run_scenario(s, recording, time_limit(10.0));
  ASSERT_EQ(out.result.status, RunStatus::sim_time_limit);
  const std::vector<Transition> mine = of_agv(recording.transitions, 0);
  ASSERT_GE(mine.size(), 2U);
  EXPECT_TRUE(mine.back().episode_done);
  EXPECT_TRUE(mine.back().truncated);
  for (std::size_t i = 0; i + 1 < mine.size(); ++i) {
    EXPECT_FALSE(mine[i].episode_done) << i;
    EXPECT_FALSE(mine[i].truncated) << i;
  }
  EXPECT_FALSE(learner.tables().front().empty());
}

TEST(RouteLearnerTruncation, ARunThatCompletesEndsEachAgvsExperienceWithATerminalTransition) {
  const ScenarioBuilder s = corridor();
  RouteQLearningPolicy learner(s.layout, deterministic_learner());
  Recording recording(learner);
  const RunOutput out = testing::run_scenario(s, recording, time_limit(2000.0));
  ASSERT_EQ(out.result.status, RunStatus::completed);
  for (std::size_t agv = 0; agv < s.tasks.size(); ++agv) {
    const std::vector<Transition> mine = of_agv(recording.transitions, agv);
    ASSERT_FALSE(mine.empty()) << agv;
    for (const Transition& t : mine) EXPECT_FALSE(t.truncated) << "agv " << agv;
    // The learner must hear that its episode ended (a terminal state, worth 0).
    EXPECT_TRUE(mine.back().episode_done) << "agv " << agv << ": the last transition, to "
                                          << s.layout.node(mine.back().to).id << ", is not marked episode_done";
  }
}

// One run of the corridor cut short at 10 s by a fresh deterministic learner:
// its table afterwards, and the bootstrap value the learner should add
// (learning_rate * discount(dt) * (Phi(s') + max Q(s', .))), recomputed here
// from where the AGV stands, with a mirror of the learner's action space.
struct CutShortRun {
  RouteQLearningPolicy::QTable table;
  double expected_shift = std::numeric_limits<double>::quiet_NaN();
  std::size_t transitions = 0;
};

CutShortRun cut_short_run(const ScenarioBuilder& s, bool force_terminal) {
  const RouteQLearningConfig config = deterministic_learner();
  RouteQLearningPolicy learner(s.layout, config);
  learner.set_training(true);
  RouteActionSpace mirror(s.layout, config.actions);
  double decided_s = 0.0, payload_kg = 0.0;
  CutShortRun out;
  Recording recording(learner);
  recording.force_terminal = force_terminal;
  recording.on_start = [&](const WorldView& world) { mirror.start_run(world.agv_count()); };
  recording.on_decide = [&](const DecisionContext& ctx) {
    if (ctx.refused_to != kNoNode) return;  // the learner does not decide then
    mirror.choose_from(ctx);                // keeps the mirror's waiting clock in step
    decided_s = ctx.world->now_s();
    payload_kg = ctx.payload_kg;
  };
  recording.before_observe = [&](const Transition& t, const WorldView& world) {
    if (!t.episode_done) return;
    const AgvSnapshot me = world.agv(t.agv);
    double bootstrap = 0.0;
    if (me.goal != kNoNode && me.node != me.goal) {
      DecisionContext ctx;
      ctx.agv = t.agv;
      ctx.node = me.node;
      ctx.heading_rad = me.heading_rad;
      ctx.phase = me.phase;
      ctx.goal = me.goal;
      ctx.payload_kg = payload_kg;
      ctx.world = &world;
      const RouteChoice choice = mirror.choose_from(ctx);
      const auto q = learner.q_values(t.agv, choice, me.phase, payload_kg);
      double best = -std::numeric_limits<double>::infinity();
      for (int a = 0; a < kRouteActionCount; ++a) {
        if (choice.valid(static_cast<RouteAction>(a))) best = std::max(best, q[static_cast<std::size_t>(a)]);
      }
      const double per_m = reward_per_m(config.reward, world.energy(), payload_kg);
      bootstrap = route_potential(config.reward, choice.best_cost_m, per_m) + best;
    }
    out.expected_shift =
        config.learning_rate * next_value_discount(config.reward, world.now_s() - decided_s) * bootstrap;
  };
  Simulation sim(s.layout, s.tasks, time_limit(10.0), recording);
  const RunResult result = sim.run();
  EXPECT_EQ(result.status, RunStatus::sim_time_limit);
  out.table = learner.tables().front();
  out.transitions = recording.transitions.size();
  return out;
}

TEST(RouteLearnerTruncation, ARunCutShortBootstrapsFromWhereTheAgvStandsInsteadOfEndingAtZero) {
  const ScenarioBuilder s = corridor();
  const CutShortRun truncated = cut_short_run(s, false);
  const CutShortRun terminal = cut_short_run(s, true);
  ASSERT_EQ(truncated.transitions, terminal.transitions);
  ASSERT_TRUE(std::isfinite(truncated.expected_shift));
  // Still 28 m or so from the rack: a state worth clearly less than an end.
  EXPECT_LT(truncated.expected_shift, -0.01);
  ASSERT_EQ(truncated.table.size(), terminal.table.size());
  // The two runs differ in the last update only, by the discounted bootstrap value.
  std::size_t differing = 0;
  for (const auto& [key, entry] : truncated.table) {
    ASSERT_TRUE(terminal.table.contains(key));
    const auto& other = terminal.table.at(key);
    EXPECT_EQ(entry.visits, other.visits);
    for (std::size_t a = 0; a < entry.delta.size(); ++a) {
      if (entry.delta[a] == other.delta[a]) continue;
      ++differing;
      EXPECT_NEAR(entry.delta[a] - other.delta[a], truncated.expected_shift, 1e-9) << "action " << a;
    }
  }
  EXPECT_EQ(differing, 1U);
}

// --- Learning a head-on in a one-lane corridor with a passing bay ----------------

// P0 W ---- C1 ---- C2 ---- C3 ---- E P1, one lane; the halt bay B off C2.
// AGV 0 (from P0) fetches at E for W, AGV 1 (from P1) at W for E: they meet
// head-on twice, and one must wait in the bay for the other to pass.
ScenarioBuilder passing_bay() {
  ScenarioBuilder s;
  s.park("P0", 0, 0).node("W", 2, 0, NodeKind::rack).node("C1", 6, 0).node("C2", 10, 0).node("C3", 14, 0);
  s.node("E", 18, 0, NodeKind::rack).park("P1", 20, 0).node("B", 10, 2, NodeKind::halt);
  s.edge("P0", "W").edge("W", "C1").edge("C1", "C2").edge("C2", "C3").edge("C3", "E").edge("E", "P1");
  s.edge("C2", "B");
  s.task("E", "W").task("W", "E");
  return s;
}

TrainingConfig with_evaluations(std::size_t episodes) {
  TrainingConfig t;
  t.episodes = episodes;
  t.max_sim_time_s = 600.0;
  t.evaluate_every = 1;
  return t;
}

SimulationConfig evaluation_run() {
  SimulationConfig c;
  c.max_sim_time_s = 600.0;
  c.seed = 1;  // TrainingConfig::evaluation_seed
  return c;
}

// Trains `policy` on the head-on with a greedy evaluation after every episode,
// then checks that the greedy policy it keeps finishes both tasks without a
// checker violation. `after_episode` sees the policy during training.
void expect_solves_the_head_on(LearningPolicy& policy, std::size_t episodes,
                               const std::function<void()>& after_episode = {}) {
  const ScenarioBuilder s = passing_bay();
  const TrainingResult trained =
      train_with_evaluations(s.layout, s.tasks, SimulationConfig{}, policy, with_evaluations(episodes),
                             [&](const EpisodeStats&) {
                               if (after_episode) after_episode();
                             });
  ASSERT_EQ(trained.episodes.size(), episodes);
  ASSERT_EQ(trained.evaluations.size(), episodes + 1);  // before the first, then after each
  for (std::size_t i = 0; i < trained.evaluations.size(); ++i) EXPECT_EQ(trained.evaluations[i].after_episodes, i);
  ASSERT_TRUE(trained.best_evaluation.has_value());
  const EpisodeStats& best = trained.evaluations[*trained.best_evaluation].stats;

  policy.set_training(false);
  const RunOutput greedy = testing::run_scenario(s, policy, evaluation_run());  // checks the trace
  EXPECT_EQ(greedy.result.status, RunStatus::completed) << to_string(greedy.result.status);
  EXPECT_EQ(greedy.result.tasks_completed, 2U);
  // keep_best: the policy kept the parameters of its best evaluation, so the
  // same greedy run gives the same result.
  EXPECT_EQ(greedy.result.tasks_completed, best.tasks_completed);
  EXPECT_DOUBLE_EQ(greedy.result.total_energy_j, best.total_energy_j);
  // The untrained policy (evaluation 0) drives like `shortest`, and the best
  // evaluation is never worse than that.
  ShortestPolicy shortest(s.layout);
  const RunOutput planned = testing::run_scenario(s, shortest, evaluation_run());
  EXPECT_EQ(trained.evaluations.front().stats.total_energy_j, planned.result.total_energy_j);
  EXPECT_LE(greedy.result.total_energy_j, planned.result.total_energy_j);
}

TEST(RouteLearners, QLearningLearnsToPassAHeadOnThroughTheBay) {
  const ScenarioBuilder s = passing_bay();
  RouteQLearningConfig config;
  config.seed = 3;
  RouteQLearningPolicy policy(s.layout, config);
  std::size_t most_entries = 0;
  expect_solves_the_head_on(policy, 40, [&] { most_entries = std::max(most_entries, policy.tables().front().size()); });
  // It did learn where the AGVs meet (whether or not those values beat the prior).
  EXPECT_GT(most_entries, 0U);
}

TEST(RouteLearners, MaddpgLearnsToPassAHeadOnThroughTheBay) {
  const ScenarioBuilder s = passing_bay();
  RouteMaddpgConfig config;
  config.seed = 3;
  RouteMaddpgPolicy policy(s.layout, config, "maddpg");
  expect_solves_the_head_on(policy, 6);
}

// --- Untrained, the route-level learners drive like `shortest` --------------------

struct PaperScenario {
  Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  std::vector<Task> tasks = load_tasks(std::string(AGVSIM_SOURCE_DIR) + "/data/paper/tasks.csv", layout);
};

RunResult run_paper(const PaperScenario& paper, RoutingPolicy& policy) {
  Simulation sim(paper.layout, paper.tasks, SimulationConfig{}, policy);
  return sim.run();
}

TEST(RouteLearners, UntrainedGreedyLearnersDriveLikeShortestOnThePaperScenario) {
  const PaperScenario paper;
  ShortestPolicy shortest(paper.layout);
  const RunResult planned = run_paper(paper, shortest);
  ASSERT_EQ(planned.tasks_completed, paper.tasks.size());
  for (const std::string name : {"qlearning", "maddpg", "eps-maddpg"}) {
    const auto learner = make_learning_policy(name, paper.layout, 1);
    learner->set_training(false);
    const RunResult r = run_paper(paper, *learner);
    EXPECT_EQ(r.status, planned.status) << name;
    EXPECT_EQ(r.tasks_completed, planned.tasks_completed) << name;
    EXPECT_DOUBLE_EQ(r.total_energy_j, planned.total_energy_j)
        << name << ": " << r.total_energy_j / 1e3 << " kJ against shortest's " << planned.total_energy_j / 1e3
        << " kJ; conflicts " << r.conflict_count() << " against " << planned.conflict_count() << "; makespan "
        << r.makespan_s << " s against " << planned.makespan_s << " s";
  }
}

// --- Model files -------------------------------------------------------------------

// A ring of two-lane aisles (A row at y = 0, B row at y = 8, joined at both
// ends and the middle) with five park spurs below the A row and five racks
// above the B row: up to five AGVs, one task each.
ScenarioBuilder ring(std::size_t agvs) {
  ScenarioBuilder s;
  for (int i = 0; i <= 6; ++i) {
    s.node("A" + std::to_string(i), 4.0 * i, 0);
    s.node("B" + std::to_string(i), 4.0 * i, 8);
    if (i > 0) {
      s.edge("A" + std::to_string(i - 1), "A" + std::to_string(i), 2);
      s.edge("B" + std::to_string(i - 1), "B" + std::to_string(i), 2);
    }
  }
  for (const int i : {0, 3, 6}) s.edge("A" + std::to_string(i), "B" + std::to_string(i), 2);
  for (int i = 1; i <= 5; ++i) {
    s.park("P" + std::to_string(i), 4.0 * i, -2).edge("P" + std::to_string(i), "A" + std::to_string(i));
    s.node("R" + std::to_string(i), 4.0 * i, 10, NodeKind::rack).edge("R" + std::to_string(i), "B" + std::to_string(i));
  }
  for (std::size_t k = 0; k < agvs; ++k) {
    // AGV k fetches from the rack two along and brings it to the rack above its own park spot.
    s.task("R" + std::to_string((k + 2) % 5 + 1), "R" + std::to_string(k + 1));
  }
  return s;
}

TrainingConfig episodes(std::size_t n) {
  TrainingConfig t;
  t.episodes = n;
  t.max_sim_time_s = 1200.0;
  return t;
}

std::string saved(const LearningPolicy& policy) {
  std::ostringstream out;
  policy.save(out);
  return out.str();
}

void load_into(LearningPolicy& policy, const std::string& text) {
  std::istringstream in(text);
  policy.load(in);
}

// Decisions of a greedy run (with a wrapper that records them).
std::vector<DecisionRecord> greedy_decisions(const ScenarioBuilder& s, LearningPolicy& policy) {
  policy.set_training(false);
  Recording recording(policy);
  testing::run_scenario(s, recording, time_limit(1200.0));
  return recording.decisions;
}

// The same learner, contested decisions at every node, so the table decides often.
RouteQLearningConfig busy_learner(std::uint64_t seed, bool shared = true) {
  RouteQLearningConfig c;
  c.seed = seed;
  c.epsilon_start = 0.5;
  c.min_visits = 1;
  c.actions.decide_only_when_contested = false;
  c.share_parameters = shared;
  return c;
}

// A small actor and critic that update within a few episodes; without the
// prior, greedy choices are the actor's own.
RouteMaddpgConfig busy_maddpg(std::uint64_t seed, bool shared = true, bool prior = false) {
  RouteMaddpgConfig c;
  c.seed = seed;
  c.maddpg.batch_size = 32;
  c.maddpg.hidden_dims = {16, 16};
  c.maddpg.actor_delay_updates = 0;
  c.min_transitions = 32;
  c.update_every = 4;
  c.use_prior = prior;
  c.actions.decide_only_when_contested = false;
  c.share_parameters = shared;
  return c;
}

TEST(RouteLearnerModels, QLearningSaveAndLoadReproduceTheSameGreedyDecisions) {
  const ScenarioBuilder s = ring(3);
  RouteQLearningPolicy trained(s.layout, busy_learner(5));
  train(s.layout, s.tasks, SimulationConfig{}, trained, episodes(8));
  ASSERT_FALSE(trained.tables().front().empty());
  const std::string text = saved(trained);

  RouteQLearningPolicy loaded(s.layout, busy_learner(77));  // another seed: only the file speaks
  load_into(loaded, text);
  EXPECT_EQ(saved(loaded), text);
  EXPECT_EQ(loaded.tables().front().size(), trained.tables().front().size());
  const auto expected = greedy_decisions(s, trained);
  const auto got = greedy_decisions(s, loaded);
  EXPECT_FALSE(expected.empty());
  EXPECT_EQ(got, expected);
}

TEST(RouteLearnerModels, MaddpgSaveAndLoadReproduceTheSameGreedyDecisions) {
  const ScenarioBuilder s = ring(3);
  RouteMaddpgPolicy trained(s.layout, busy_maddpg(5), "maddpg");
  train(s.layout, s.tasks, SimulationConfig{}, trained, episodes(3));
  EXPECT_GT(trained.updates(), 0U);
  const std::string text = saved(trained);

  RouteMaddpgPolicy loaded(s.layout, busy_maddpg(77), "maddpg");  // other initial weights
  EXPECT_NE(saved(loaded), text);
  load_into(loaded, text);
  EXPECT_EQ(saved(loaded), text);
  const auto expected = greedy_decisions(s, trained);
  const auto got = greedy_decisions(s, loaded);
  EXPECT_FALSE(expected.empty());
  EXPECT_EQ(got, expected);
}

TEST(RouteLearnerModels, ASharedModelTrainedWithThreeAgvsDrivesFive) {
  const ScenarioBuilder three = ring(3), five = ring(5);
  // The default learners (planner prior, SPIBB), so the five-AGV run finishes.
  RouteQLearningConfig q_config;
  q_config.seed = 2;
  RouteQLearningPolicy q(three.layout, q_config);
  train(three.layout, three.tasks, SimulationConfig{}, q, episodes(5));
  RouteMaddpgPolicy m(three.layout, busy_maddpg(2, true, true), "maddpg");
  train(three.layout, three.tasks, SimulationConfig{}, m, episodes(2));
  for (LearningPolicy* trained : std::vector<LearningPolicy*>{&q, &m}) {
    EXPECT_TRUE(trained->portable()) << trained->name();
    EXPECT_EQ(trained->agent_count(), 0U) << trained->name();  // the model file names no fleet size
  }
  q_config.seed = 9;
  RouteQLearningPolicy q5(five.layout, q_config);
  load_into(q5, saved(q));
  RouteMaddpgPolicy m5(five.layout, busy_maddpg(9, true, true), "maddpg");
  load_into(m5, saved(m));
  for (LearningPolicy* loaded : std::vector<LearningPolicy*>{&q5, &m5}) {
    loaded->set_training(false);
    RunOutput out;
    ASSERT_NO_THROW(out = testing::run_scenario(five, *loaded, time_limit(1200.0))) << loaded->name();
    EXPECT_EQ(out.result.agvs.size(), 5U);
    EXPECT_EQ(out.result.tasks_completed, 5U) << loaded->name() << " " << to_string(out.result.status);
  }
  // The header such a model gets fits any fleet.
  ModelFile file;
  file.header.policy = "qlearning";
  file.header.agents = q.agent_count();
  EXPECT_NO_THROW(check_model_fits(file, "shared.model", "qlearning", five.layout, 5));
}

TEST(RouteLearnerModels, APerAgvQLearningModelRefusesAnotherFleetSize) {
  const ScenarioBuilder three = ring(3), five = ring(5);
  RouteQLearningPolicy q(three.layout, busy_learner(2, false));
  train(three.layout, three.tasks, SimulationConfig{}, q, episodes(3));
  EXPECT_FALSE(q.portable());
  EXPECT_EQ(q.agent_count(), 3U);
  // The model file's header names the fleet, and loading checks it.
  ModelFile file;
  file.header.policy = "qlearning";
  file.header.layout_fingerprint = layout_fingerprint(three.layout);
  file.header.agents = q.agent_count();
  EXPECT_NO_THROW(check_model_fits(file, "q.model", "qlearning", three.layout, 3));
  EXPECT_THROW(check_model_fits(file, "q.model", "qlearning", five.layout, 5), std::exception);
  // A shared policy cannot read it either.
  RouteQLearningPolicy shared(three.layout, busy_learner(2, true));
  EXPECT_THROW(load_into(shared, saved(q)), std::runtime_error);
  // Nor does the policy itself run a fleet of another size with it.
  RouteQLearningPolicy q5(five.layout, busy_learner(9, false));
  load_into(q5, saved(q));
  EXPECT_EQ(q5.agent_count(), 3U);
  q5.set_training(false);
  Simulation sim(five.layout, five.tasks, time_limit(1200.0), q5);
  EXPECT_THROW(sim.run(), std::exception) << "a table per AGV for 3 AGVs drove 5";
}

TEST(RouteLearnerModels, APerAgvMaddpgModelRefusesAnotherFleetSize) {
  const ScenarioBuilder three = ring(3), five = ring(5);
  RouteMaddpgPolicy m(three.layout, busy_maddpg(2, false), "maddpg");
  train(three.layout, three.tasks, SimulationConfig{}, m, episodes(1));
  EXPECT_FALSE(m.portable());
  EXPECT_EQ(m.agent_count(), 3U);
  RouteMaddpgPolicy m5(five.layout, busy_maddpg(9, false), "maddpg");
  load_into(m5, saved(m));
  m5.set_training(false);
  Simulation sim(five.layout, five.tasks, time_limit(1200.0), m5);
  EXPECT_THROW(sim.run(), std::invalid_argument);
  RouteMaddpgPolicy shared(three.layout, busy_maddpg(2, true), "maddpg");
  EXPECT_THROW(load_into(shared, saved(m)), std::runtime_error);
}

}  // namespace
}  // namespace agvsim
