// Tabular Q-learning on the real engine: a 3x3 grid, one AGV, one task.
#include "agvsim/policies/q_learning_policy.hpp"
#include "agvsim/policies/shortest_policy.hpp"
#include "agvsim/policies/training.hpp"

#include "support/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;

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

}  // namespace
}  // namespace agvsim
