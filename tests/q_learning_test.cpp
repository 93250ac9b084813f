// Tabular Q-learning on the real engine: a 3x3 grid, one AGV, one task.
#include "agvsim/policies/q_learning_policy.hpp"
#include "agvsim/policies/shortest_policy.hpp"
#include "agvsim/policies/training.hpp"

#include "support/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <sstream>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

// A world frozen where the test puts it, so decide() and observe() can be
// driven one call at a time; the safety layer grants every move.
class FrozenWorld final : public WorldView {
 public:
  explicit FrozenWorld(const Layout& layout) : layout_(&layout) {}
  const Layout& layout() const override { return *layout_; }
  const MotionConfig& motion() const override { return motion_; }
  const EnergyModel& energy() const override { return energy_; }
  double now_s() const override { return 0.0; }
  std::size_t agv_count() const override { return agvs.size(); }
  AgvSnapshot agv(std::size_t index) const override { return agvs.at(index); }
  std::optional<std::size_t> node_holder(NodeIndex /*node*/) const override { return std::nullopt; }
  bool can_move(std::size_t /*agv*/, NodeIndex /*to*/) const override { return true; }

  std::vector<AgvSnapshot> agvs;

 private:
  const Layout* layout_;
  MotionConfig motion_;
  EnergyModel energy_;
};

// A (0,0) with B 2 m east of it, a dead end, and N 2 m north, another.
ScenarioBuilder junction() {
  ScenarioBuilder s;
  s.node("A", 0.0, 0.0).node("B", 2.0, 0.0).node("N", 0.0, 2.0);
  s.edge("A", "B").edge("A", "N");
  return s;
}

constexpr double kEast = 0.0;
constexpr double kNorth = 1.5707963267948966;
constexpr double kWest = 3.141592653589793;

// Puts AGV 0 at `node` and asks the policy for its action there.
Action decide_at(QLearningPolicy& policy, FrozenWorld& world, NodeIndex node, double heading_rad,
                 NodeIndex goal) {
  world.agvs.assign(1, AgvSnapshot{node, kNoNode, heading_rad, AgvActivity::idle, TaskPhase::to_load, goal});
  DecisionContext ctx;
  ctx.node = node;
  ctx.heading_rad = heading_rad;
  ctx.phase = TaskPhase::to_load;
  ctx.goal = goal;
  ctx.world = &world;
  return policy.decide(ctx).action;
}

// One AGV's Q-table, read in through load() (the model file format).
void load_table(QLearningPolicy& policy,
                const std::vector<std::pair<QLearningPolicy::StateKey, QLearningPolicy::ActionValues>>& rows) {
  std::stringstream file;
  file << "agvsim-qtables 1 1 0\n" << rows.size() << '\n';
  file.precision(17);
  for (const auto& [key, q] : rows) {
    file << key;
    for (const double v : q) file << ' ' << v;
    file << '\n';
  }
  policy.load(file);
}

// Greedy while training, so the updates below are deterministic.
QLearningConfig greedy_learner() {
  QLearningConfig c;
  c.epsilon_start = 0.0;
  c.epsilon_min = 0.0;
  return c;
}

// g<x><y> at (2x, 2y) m, 4-connected; the park spot P hangs off g00 to the west.
ScenarioBuilder grid_scenario() {
  ScenarioBuilder s;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) s.node("g" + std::to_string(x) + std::to_string(y), 2.0 * x, 2.0 * y);
  }
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      const std::string here = "g" + std::to_string(x) + std::to_string(y);
      if (x < 2) s.edge(here, "g" + std::to_string(x + 1) + std::to_string(y));
      if (y < 2) s.edge(here, "g" + std::to_string(x) + std::to_string(y + 1));
    }
  }
  s.park("P", -2.0, 0.0);
  s.edge("P", "g00");
  s.task("g22", "g20");
  return s;
}

QLearningConfig fast_schedule(std::uint64_t seed) {
  QLearningConfig c;
  c.seed = seed;
  c.epsilon_decay_per_episode = 0.98;
  return c;
}

TrainingConfig episodes(std::size_t n) {
  TrainingConfig t;
  t.episodes = n;
  t.max_sim_time_s = 2000.0;
  return t;
}

TEST(QLearningPolicy, GreedyPolicyAfterTrainingFinishesTheTaskInFewerDecisions) {
  const ScenarioBuilder s = grid_scenario();
  QLearningPolicy policy(s.layout, fast_schedule(3));
  const auto trained = train(s.layout, s.tasks, SimulationConfig{}, policy, episodes(300));
  const auto greedy = evaluate(s.layout, s.tasks, SimulationConfig{}, policy, episodes(3));
  ASSERT_EQ(greedy.size(), 3U);
  for (const EpisodeStats& e : greedy) {
    EXPECT_EQ(e.status, RunStatus::completed);
    EXPECT_EQ(e.tasks_completed, 1U);
    EXPECT_LT(e.decisions, trained.front().decisions);
    EXPECT_DOUBLE_EQ(e.exploration_rate, 0.0);
  }
  EXPECT_LT(greedy.front().total_energy_j, trained.front().total_energy_j);
  // The reward steers toward the shortest route's energy, so the learnt route
  // should be about as cheap as the planner's.
  ShortestPolicy shortest(s.layout);
  const auto planned = testing::run_scenario(s, shortest);
  EXPECT_LE(greedy.front().total_energy_j, 1.1 * planned.result.total_energy_j);
}

TEST(QLearningPolicy, TwoAgvsLearnToFinishBothTasksWithoutMoreEnergyThanThePlanner) {
  // A second AGV parked off g20 crosses the first one's way (g00 -> g02), so
  // the learners meet refusals while exploring.
  ScenarioBuilder s = grid_scenario();
  s.park("Q", 6.0, -2.0);
  s.edge("Q", "g20");
  s.task("g00", "g02");
  QLearningPolicy policy(s.layout, fast_schedule(2));
  const auto trained = train(s.layout, s.tasks, SimulationConfig{}, policy, episodes(400));
  const auto greedy = evaluate(s.layout, s.tasks, SimulationConfig{}, policy, episodes(1));
  EXPECT_EQ(greedy.front().status, RunStatus::completed);
  EXPECT_EQ(greedy.front().tasks_completed, 2U);
  EXPECT_LT(greedy.front().decisions, trained.front().decisions);
  ShortestPolicy shortest(s.layout);
  const auto planned = testing::run_scenario(s, shortest);
  EXPECT_LE(greedy.front().total_energy_j, 1.1 * planned.result.total_energy_j);
}

TEST(QLearningPolicy, UntrainedGreedyPolicyDoesNotFinish) {
  // What the training test above gains against: all-zero Q values pick
  // "forward" everywhere, which soon runs into a wall for good.
  const ScenarioBuilder s = grid_scenario();
  QLearningPolicy policy(s.layout, fast_schedule(3));
  const auto greedy = evaluate(s.layout, s.tasks, SimulationConfig{}, policy, episodes(1));
  EXPECT_NE(greedy.front().status, RunStatus::completed);
}

TEST(QLearningPolicy, SameSeedGivesIdenticalTablesAndEpisodes) {
  const ScenarioBuilder s = grid_scenario();
  QLearningPolicy a(s.layout, fast_schedule(11));
  QLearningPolicy b(s.layout, fast_schedule(11));
  const auto stats_a = train(s.layout, s.tasks, SimulationConfig{}, a, episodes(40));
  const auto stats_b = train(s.layout, s.tasks, SimulationConfig{}, b, episodes(40));
  ASSERT_EQ(stats_a.size(), stats_b.size());
  for (std::size_t e = 0; e < stats_a.size(); ++e) {
    EXPECT_EQ(stats_a[e].total_reward, stats_b[e].total_reward);
    EXPECT_EQ(stats_a[e].decisions, stats_b[e].decisions);
    EXPECT_EQ(stats_a[e].total_energy_j, stats_b[e].total_energy_j);
    EXPECT_EQ(stats_a[e].makespan_s, stats_b[e].makespan_s);
  }
  EXPECT_FALSE(a.q_tables().front().empty());
  EXPECT_EQ(a.q_tables(), b.q_tables());
}

TEST(QLearningPolicy, DifferentSeedsExploreDifferently) {
  const ScenarioBuilder s = grid_scenario();
  QLearningPolicy a(s.layout, fast_schedule(1));
  QLearningPolicy b(s.layout, fast_schedule(2));
  train(s.layout, s.tasks, SimulationConfig{}, a, episodes(5));
  train(s.layout, s.tasks, SimulationConfig{}, b, episodes(5));
  EXPECT_NE(a.q_tables(), b.q_tables());
}

TEST(QLearningPolicy, EpisodeRewardsAreFinite) {
  const ScenarioBuilder s = grid_scenario();
  QLearningPolicy policy(s.layout, fast_schedule(5));
  for (const EpisodeStats& e : train(s.layout, s.tasks, SimulationConfig{}, policy, episodes(20))) {
    EXPECT_TRUE(std::isfinite(e.total_reward)) << "episode " << e.episode;
    EXPECT_NE(e.total_reward, 0.0);
  }
}

TEST(QLearningPolicy, ExplorationDecaysPerTrainingEpisodeToItsFloor) {
  const ScenarioBuilder s = grid_scenario();
  QLearningConfig config = fast_schedule(5);
  config.epsilon_decay_per_episode = 0.5;
  config.epsilon_min = 0.1;
  QLearningPolicy policy(s.layout, config);
  const auto stats = train(s.layout, s.tasks, SimulationConfig{}, policy, episodes(6));
  EXPECT_DOUBLE_EQ(stats[0].exploration_rate, 1.0);
  EXPECT_DOUBLE_EQ(stats[1].exploration_rate, 0.5);
  EXPECT_DOUBLE_EQ(stats[3].exploration_rate, 0.125);
  EXPECT_DOUBLE_EQ(stats[4].exploration_rate, 0.1);
  EXPECT_DOUBLE_EQ(stats[5].exploration_rate, 0.1);
  EXPECT_EQ(policy.training_episodes(), 6U);
}

TEST(QLearningPolicy, EvaluationLeavesTheTablesAlone) {
  const ScenarioBuilder s = grid_scenario();
  QLearningPolicy policy(s.layout, fast_schedule(5));
  train(s.layout, s.tasks, SimulationConfig{}, policy, episodes(10));
  const auto before = policy.q_tables();
  evaluate(s.layout, s.tasks, SimulationConfig{}, policy, episodes(2));
  EXPECT_EQ(policy.q_tables(), before);
  EXPECT_TRUE(policy.training());  // restored after evaluation
  EXPECT_EQ(policy.training_episodes(), 10U);
}

TEST(QLearningPolicy, ProgressCallbackSeesEveryEpisode) {
  const ScenarioBuilder s = grid_scenario();
  QLearningPolicy policy(s.layout, fast_schedule(5));
  std::vector<std::size_t> seen;
  train(s.layout, s.tasks, SimulationConfig{}, policy, episodes(4),
        [&seen](const EpisodeStats& e) { seen.push_back(e.episode); });
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 1, 2, 3}));
}

TEST(QLearningPolicy, StateKeySeparatesNodePhaseHeadingAndMask) {
  const auto key = QLearningPolicy::state_key(3, TaskPhase::loaded, 1, 0b0101);
  EXPECT_NE(key, QLearningPolicy::state_key(4, TaskPhase::loaded, 1, 0b0101));
  EXPECT_NE(key, QLearningPolicy::state_key(3, TaskPhase::to_load, 1, 0b0101));
  EXPECT_NE(key, QLearningPolicy::state_key(3, TaskPhase::loaded, 2, 0b0101));
  EXPECT_NE(key, QLearningPolicy::state_key(3, TaskPhase::loaded, 1, 0b0100));
}

TEST(QLearningPolicy, RandomActionsAreUniformOverTheValidActionsOnly) {
  // At the dead end B facing east only backward (to A) and halt are valid.
  const ScenarioBuilder s = junction();
  FrozenWorld world(s.layout);
  QLearningPolicy policy(s.layout);  // epsilon 1 in its first episode
  world.agvs.resize(1);
  policy.start_run(world);
  ASSERT_DOUBLE_EQ(policy.exploration_rate(), 1.0);
  int backward = 0, halt = 0;
  const int draws = 2000;
  for (int k = 0; k < draws; ++k) {
    const Action a = decide_at(policy, world, s.at("B"), kEast, s.at("N"));
    ASSERT_TRUE(a == Action::backward || a == Action::halt) << to_string(a);
    (a == Action::backward ? backward : halt) += 1;
  }
  // Uniform over two: 1000 each, give or take a few standard deviations (22).
  EXPECT_GT(backward, 900);
  EXPECT_GT(halt, 900);
}

TEST(QLearningPolicy, GreedyTiesGoToTheFirstValidActionInActionOrder) {
  // N's only edge runs south; with every value equal the greedy AGV takes
  // it, whichever relative direction it lies in, not "forward" into a wall.
  const ScenarioBuilder s = junction();
  FrozenWorld world(s.layout);
  QLearningPolicy policy(s.layout);
  policy.set_training(false);
  world.agvs.resize(1);
  policy.start_run(world);
  EXPECT_EQ(decide_at(policy, world, s.at("N"), kEast, s.at("B")), Action::right);
  EXPECT_EQ(decide_at(policy, world, s.at("N"), kNorth, s.at("B")), Action::backward);
  EXPECT_EQ(decide_at(policy, world, s.at("N"), kWest, s.at("B")), Action::left);
  // Where forward is valid it is the first.
  EXPECT_EQ(decide_at(policy, world, s.at("A"), kEast, s.at("B")), Action::forward);
}

TEST(QLearningPolicy, GreedyNeverPicksAnInvalidActionHoweverHighItsValue) {
  const ScenarioBuilder s = junction();
  FrozenWorld world(s.layout);
  QLearningPolicy policy(s.layout);
  policy.set_training(false);
  // B facing east: only backward is free (mask bit 1).
  load_table(policy, {{QLearningPolicy::state_key(s.at("B"), TaskPhase::to_load, 0, 0b0010),
                       {100.0, -1.0, 50.0, 50.0, -2.0}}});
  world.agvs.resize(1);
  policy.start_run(world);
  EXPECT_EQ(decide_at(policy, world, s.at("B"), kEast, s.at("N")), Action::backward);
}

// A decision at A facing east (forward to B valued 2), then the move A -> B.
struct StepFromAToB {
  ScenarioBuilder s = junction();
  FrozenWorld world{s.layout};
  QLearningPolicy policy{s.layout, greedy_learner()};
  QLearningPolicy::StateKey at_a = QLearningPolicy::state_key(s.at("A"), TaskPhase::to_load, 0, 0b0101);
  QLearningPolicy::StateKey at_b = QLearningPolicy::state_key(s.at("B"), TaskPhase::to_load, 0, 0b0010);

  StepFromAToB() {
    // At B the invalid forward is valued highest; the valid best is backward, 3.
    load_table(policy, {{at_a, {2.0, 0.0, 0.0, 0.0, 0.0}}, {at_b, {100.0, 3.0, 0.0, 0.0, -1.0}}});
    world.agvs.resize(1);
    policy.start_run(world);
    EXPECT_EQ(decide_at(policy, world, s.at("A"), kEast, s.at("N")), Action::forward);
    world.agvs[0].node = s.at("B");  // where it stands after the move
  }
  Transition move(bool episode_done, bool truncated) const {
    Transition t;
    t.from = s.at("A");
    t.to = s.at("B");
    t.goal = s.at("N");
    t.phase = TaskPhase::to_load;
    t.action = Action::forward;
    t.speed_mps = 1.0;
    t.duration_s = 2.0;
    t.energy_j = 200.0;
    t.distance_m = 2.0;
    t.episode_done = episode_done;
    t.truncated = truncated;
    return t;
  }
  double q_forward_at_a() const { return policy.q_tables().front().at(at_a)[0]; }
  double reward() const { return policy.last_rewards().front().total; }
};

TEST(QLearningPolicy, TdTargetTakesTheMaxOverTheNextStatesValidActionsOnly) {
  StepFromAToB run;
  run.policy.observe(run.move(false, false));
  EXPECT_EQ(decide_at(run.policy, run.world, run.s.at("B"), kEast, run.s.at("N")), Action::backward);
  const double alpha = 0.15, gamma = 0.99;
  EXPECT_NEAR(run.q_forward_at_a(), 2.0 + alpha * (run.reward() + gamma * 3.0 - 2.0), 1e-12);
}

TEST(QLearningPolicy, TruncatedTransitionBootstrapsFromWhereTheAgvStands) {
  StepFromAToB run;
  run.policy.observe(run.move(true, true));
  const double alpha = 0.15, gamma = 0.99;
  EXPECT_NEAR(run.q_forward_at_a(), 2.0 + alpha * (run.reward() + gamma * 3.0 - 2.0), 1e-12);
}

TEST(QLearningPolicy, TerminalTransitionTargetsTheRewardAlone) {
  StepFromAToB run;
  run.policy.observe(run.move(true, false));
  EXPECT_NEAR(run.q_forward_at_a(), 2.0 + 0.15 * (run.reward() - 2.0), 1e-12);
}

TEST(QLearningPolicy, RunCutShortBeforeTheNextDecisionBootstrapsAtTheEnd) {
  // The move was observed, then the run ended (a limit hit while loading):
  // no next decision, so end_run bootstraps from where the AGV stands.
  StepFromAToB run;
  run.policy.observe(run.move(false, false));
  run.policy.end_run(run.world);
  EXPECT_NEAR(run.q_forward_at_a(), 2.0 + 0.15 * (run.reward() + 0.99 * 3.0 - 2.0), 1e-12);
}

}  // namespace
}  // namespace agvsim
