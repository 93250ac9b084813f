// MADDPG parts: the joint experience store, the TD target, the update, and
// a learner that solves a tiny layout.
//
// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// when Eigen vectorises with -march=native (AGVSIM_NATIVE).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "support/scenario_builder.hpp"

#include "agvsim/policies/learning/gumbel_softmax.hpp"
#include "agvsim/policies/learning/joint_experience.hpp"
#include "agvsim/policies/learning/maddpg.hpp"
#include "agvsim/policies/maddpg_policy.hpp"
#include "agvsim/policies/training.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace agvsim {
namespace {

using learning::JointExperience;
using learning::JointExperienceConfig;
using learning::MaddpgConfig;
using learning::MaddpgLearner;

TEST(JointExperience, SamplesOnlyTheAgentsOwnTransitionsWithJointSnapshots) {
  JointExperience store(JointExperienceConfig{2, 3, 2, 10});
  Eigen::MatrixXd obs(3, 2), act(2, 2);
  obs << 1, 4, 2, 5, 3, 6;
  act << 1, 0, 0, 1;
  const auto s0 = store.add_snapshot(obs, act);
  const auto s1 = store.add_snapshot(obs * 10, act);
  store.add_transition(1, s0, s1, 7.5, true);
  EXPECT_EQ(store.transition_count(0), 0u);
  ASSERT_EQ(store.transition_count(1), 1u);
  std::mt19937_64 rng(1);
  const auto batch = store.sample(1, 4, rng);
  ASSERT_EQ(batch.observations().rows(), 6);
  ASSERT_EQ(batch.observations().cols(), 4);
  // Agent 0's observation first, then agent 1's.
  EXPECT_EQ(batch.observations().col(2), (Eigen::VectorXf(6) << 1, 2, 3, 4, 5, 6).finished());
  EXPECT_EQ(batch.next_observations()(5, 0), 60.0f);
  EXPECT_EQ(batch.actions().col(0), (Eigen::VectorXf(4) << 1, 0, 0, 1).finished());
  EXPECT_EQ(batch.next_actions().col(0), batch.actions().col(0));
  // One transition drawn four times: its two snapshots, each stored once.
  EXPECT_EQ(batch.snapshot_observations.cols(), 2);
  EXPECT_EQ(batch.rewards[3], 7.5f);
  EXPECT_EQ(batch.dones[0], 1.0f);
}

TEST(JointExperience, BatchKeepsEachSnapshotOnceAndEverySampleFindsItsOwn) {
  // A chain of decisions: transition t runs from snapshot t to t + 1, so
  // most snapshots are o of one sample and o' of another.
  JointExperience store(JointExperienceConfig{1, 1, 1, 16});
  std::vector<JointExperience::SnapshotId> ids;
  for (int s = 0; s < 6; ++s) {
    ids.push_back(
        store.add_snapshot(Eigen::MatrixXd::Constant(1, 1, s), Eigen::MatrixXd::Constant(1, 1, -s)));
  }
  for (std::size_t t = 0; t + 1 < ids.size(); ++t) {
    store.add_transition(0, ids[t], ids[t + 1], static_cast<double>(t), false);
  }
  std::mt19937_64 rng(2);
  const auto batch = store.sample(0, 200, rng);
  EXPECT_EQ(batch.snapshot_observations.cols(), 6);
  EXPECT_LT(batch.first_to_column, batch.from_columns);  // snapshots 1..4 are both
  const Eigen::MatrixXf o = batch.observations(), a = batch.actions();
  const Eigen::MatrixXf next_o = batch.next_observations(), next_a = batch.next_actions();
  for (Eigen::Index c = 0; c < batch.size(); ++c) {
    EXPECT_EQ(next_o(0, c), o(0, c) + 1.0f);
    EXPECT_EQ(a(0, c), -o(0, c));
    EXPECT_EQ(next_a(0, c), -next_o(0, c));
    EXPECT_EQ(batch.rewards[c], o(0, c));
  }
}

TEST(JointExperience, DropsTransitionsWhoseSnapshotsWereOverwritten) {
  JointExperience store(JointExperienceConfig{1, 1, 1, 3});
  const Eigen::MatrixXd one = Eigen::MatrixXd::Ones(1, 1);
  const auto a = store.add_snapshot(one, one);
  const auto b = store.add_snapshot(one, one);
  store.add_transition(0, a, b, 1.0, false);
  EXPECT_EQ(store.transition_count(0), 1u);
  store.add_snapshot(one, one);
  store.add_snapshot(one, one);  // overwrites snapshot a
  EXPECT_EQ(store.transition_count(0), 0u);
}

learning::JointBatch random_batch(std::size_t agents, Eigen::Index obs, Eigen::Index b,
                                  std::mt19937_64& rng, float done) {
  std::normal_distribution<float> z;
  auto random = [&](Eigen::Index r, Eigen::Index c) {
    return Eigen::MatrixXf::NullaryExpr(r, c, [&] { return z(rng); });
  };
  const auto n = static_cast<Eigen::Index>(agents);
  Eigen::MatrixXf actions = Eigen::MatrixXf::Zero(n * 5, b);
  for (Eigen::Index c = 0; c < b; ++c) {
    for (Eigen::Index j = 0; j < n; ++j) actions(j * 5 + (c + j) % 5, c) = 1.0f;
  }
  return learning::dense_joint_batch(random(n * obs, b), actions, random(1, b), random(n * obs, b),
                                     actions.reverse(), Eigen::RowVectorXf::Constant(b, done));
}

TEST(MaddpgLearner, TdTargetIsTheRewardAtTheEndOfAnEpisode) {
  std::mt19937_64 rng(3);
  MaddpgLearner learner(2, 4, 5, MaddpgConfig{}, rng);
  const auto batch = random_batch(2, 4, 8, rng, 1.0f);
  const Eigen::RowVectorXf y = learner.td_targets(0, batch, rng);
  EXPECT_TRUE(y.isApprox(batch.rewards));
}

TEST(MaddpgLearner, TdTargetAddsTheDiscountedTargetCriticValue) {
  std::mt19937_64 rng(4);
  MaddpgConfig config;
  MaddpgLearner learner(2, 4, 5, config, rng);
  const auto batch = random_batch(2, 4, 8, rng, 0.0f);
  std::mt19937_64 draw(11), replay(11);
  const Eigen::RowVectorXf y = learner.td_targets(1, batch, draw);
  // By hand: the others' stored next actions, agent 1's own from a Gumbel-
  // softmax of its actor (targets equal the online networks before any
  // update), then y = r + gamma * Q_1(x', a').
  Eigen::MatrixXf next_actions = batch.next_actions();
  next_actions.middleRows(5, 5) = learning::gumbel_softmax(
      learner.actor_logits(1, batch.next_observations().middleRows(4, 4)), config.gumbel_temperature,
      replay);
  const Eigen::RowVectorXf q = learner.critic_value(1, batch.next_observations(), next_actions);
  EXPECT_TRUE(y.isApprox(batch.rewards + static_cast<float>(config.discount) * q, 1e-5f));
}

TEST(MaddpgLearner, RepeatedUpdatesFitTheCritic) {
  for (const bool shared : {false, true}) {
    std::mt19937_64 rng(5);
    MaddpgConfig config;
    config.critic_learning_rate = 0.005;
    config.share_parameters = shared;
    MaddpgLearner learner(2, 4, 5, config, rng);
    const auto batch = random_batch(2, 4, 64, rng, 1.0f);  // done: targets are the rewards
    const double first = learner.update(1, batch, rng).critic_loss;
    double last = first;
    for (int k = 0; k < 200; ++k) last = learner.update(1, batch, rng).critic_loss;
    EXPECT_LT(last, 0.5 * first) << "shared " << shared;
  }
}

TEST(MaddpgLearner, ActorStepsRaiseTheCriticsValueOfTheActorsActions) {
  for (const bool shared : {false, true}) {
    std::mt19937_64 rng(8);
    MaddpgConfig config;
    config.critic_learning_rate = 1e-9;  // the critic stays (almost) where it is
    config.share_parameters = shared;
    MaddpgLearner learner(2, 4, 5, config, rng);
    const auto batch = random_batch(2, 4, 256, rng, 1.0f);
    // Q_0 with agent 0's action the actor's greedy one, the others' as stored.
    const auto value_of_greedy_actions = [&] {
      Eigen::MatrixXf actions = batch.actions();
      actions.topRows(5) =
          learning::one_hot_argmax(learner.actor_logits(0, batch.observations().topRows(4)));
      return learner.critic_value(0, batch.observations(), actions).mean();
    };
    const float before = value_of_greedy_actions();
    for (int k = 0; k < 100; ++k) learner.update(0, batch, rng);
    EXPECT_GT(value_of_greedy_actions(), before + 0.05f) << "shared " << shared;
  }
}

TEST(MaddpgLearner, UpdateOnSharedSnapshotsEqualsTheUpdateOnOneColumnPerSample) {
  // A batch from the store reads each snapshot once; the same samples spelt
  // out column by column must give the same step.
  JointExperience store(JointExperienceConfig{2, 4, 5, 64});
  std::mt19937_64 rng(12);
  std::normal_distribution<double> z;
  std::vector<JointExperience::SnapshotId> ids;
  for (int s = 0; s < 12; ++s) {
    const Eigen::MatrixXd obs = Eigen::MatrixXd::NullaryExpr(4, 2, [&] { return z(rng); });
    Eigen::MatrixXd act = Eigen::MatrixXd::Zero(5, 2);
    act(s % 5, 0) = act((s + 2) % 5, 1) = 1.0;
    ids.push_back(store.add_snapshot(obs, act));
  }
  for (std::size_t t = 0; t + 1 < ids.size(); ++t) {
    store.add_transition(1, ids[t], ids[t + 1], z(rng), t == 5);
  }
  const auto shared = store.sample(1, 256, rng);
  ASSERT_LT(shared.snapshot_observations.cols(), 20);
  const auto dense = learning::dense_joint_batch(shared.observations(), shared.actions(), shared.rewards,
                                                 shared.next_observations(), shared.next_actions(),
                                                 shared.dones);
  std::mt19937_64 init_a(13), init_b(13), draw_a(14), draw_b(14);
  MaddpgLearner a(2, 4, 5, MaddpgConfig{}, init_a);
  MaddpgLearner b(2, 4, 5, MaddpgConfig{}, init_b);
  for (int k = 0; k < 3; ++k) {
    const auto sa = a.update(1, shared, draw_a);
    const auto sb = b.update(1, dense, draw_b);
    EXPECT_NEAR(sa.critic_loss, sb.critic_loss, 1e-5 * (1.0 + sb.critic_loss));
    EXPECT_NEAR(sa.actor_loss, sb.actor_loss, 1e-5 * (1.0 + std::abs(sb.actor_loss)));
  }
  const Eigen::MatrixXf obs = dense.observations().middleRows(4, 4);
  EXPECT_TRUE(a.actor_logits(1, obs).isApprox(b.actor_logits(1, obs), 1e-4f));
  EXPECT_TRUE(a.critic_value(1, dense.observations(), dense.actions())
                  .isApprox(b.critic_value(1, dense.observations(), dense.actions()), 1e-4f));
}

TEST(MaddpgLearner, SavedModelLoadsBackIntoTheSameSizesOnly) {
  std::mt19937_64 rng(6);
  MaddpgLearner a(3, 4, 5, MaddpgConfig{}, rng);
  std::stringstream file;
  a.write(file);
  MaddpgLearner b(3, 4, 5, MaddpgConfig{}, rng);
  b.read(file);
  const Eigen::MatrixXf obs = Eigen::MatrixXf::Random(4, 2);
  EXPECT_EQ(a.actor_logits(2, obs), b.actor_logits(2, obs));
  std::stringstream again;
  a.write(again);
  MaddpgLearner other(2, 4, 5, MaddpgConfig{}, rng);
  EXPECT_THROW(other.read(again), learning::MlpFormatError);
}

// One AGV in a short corridor: park P, then a - b - c - d; load at b, unload at d.
testing::ScenarioBuilder corridor() {
  testing::ScenarioBuilder s;
  s.park("P", 0, -1.5);
  for (int i = 0; i < 4; ++i) s.node(std::string(1, static_cast<char>('a' + i)), 1.5 * i, 0.0);
  s.edge("P", "a").edge("a", "b").edge("b", "c").edge("c", "d");
  s.task("b", "d");
  return s;
}

// Whether a MADDPG policy trained from `seed` then finishes the corridor's
// task in every evaluation episode.
bool solves_corridor(std::uint64_t seed) {
  const auto s = corridor();
  MaddpgPolicyConfig config;
  config.seed = seed;
  config.maddpg.batch_size = 64;
  config.min_transitions = 64;
  config.update_every = 4;
  MaddpgPolicy policy(s.layout, config, "maddpg");
  SimulationConfig sim;
  TrainingConfig training;
  training.episodes = 300;
  training.max_sim_time_s = 200.0;
  train(s.layout, s.tasks, sim, policy, training, [](const EpisodeStats& e) {
    if (std::getenv("AGVSIM_VERBOSE")) {
      std::printf("ep %zu reward %.1f tasks %zu decisions %zu status %d\n", e.episode, e.total_reward,
                  e.tasks_completed, e.decisions, static_cast<int>(e.status));
    }
  });
  EXPECT_GT(policy.updates(), 0u);
  training.episodes = 3;
  const auto eval = evaluate(s.layout, s.tasks, sim, policy, training);
  return std::all_of(eval.begin(), eval.end(), [](const EpisodeStats& e) {
    return e.tasks_completed == 1 && e.status == RunStatus::completed;
  });
}

TEST(MaddpgPolicy, LearnsToCarryOutATaskInAShortCorridor) {
  // A seed's run is chaotic: float rounding, which differs between builds
  // (-O2/-O3, -march=native), decides whether that seed learns within 300
  // episodes (about 3 seeds in 4 do). A broken learner solves none, so the
  // test asks for one of three seeds.
  bool solved = false;
  for (const std::uint64_t seed : {7u, 8u, 9u}) {
    if ((solved = solves_corridor(seed))) break;
  }
  EXPECT_TRUE(solved);
}

// A world frozen where the test puts it (one AGV; every move granted), so
// decide() and observe() can be driven one call at a time.
class FrozenWorld final : public WorldView {
 public:
  FrozenWorld(const Layout& layout, EnergyConfig energy = {}) : layout_(&layout), energy_(energy) {}
  const Layout& layout() const override { return *layout_; }
  const MotionConfig& motion() const override { return motion_; }
  const EnergyModel& energy() const override { return energy_; }
  double now_s() const override { return 0.0; }
  std::size_t agv_count() const override { return 1; }
  AgvSnapshot agv(std::size_t /*index*/) const override { return me; }
  std::optional<std::size_t> node_holder(NodeIndex /*node*/) const override { return std::nullopt; }
  bool can_move(std::size_t /*agv*/, NodeIndex /*to*/) const override { return true; }

  AgvSnapshot me;

 private:
  const Layout* layout_;
  MotionConfig motion_;
  EnergyModel energy_;
};

// Puts the AGV at `node` and asks the policy for its action there.
Action decide_at(MaddpgPolicy& policy, FrozenWorld& world, NodeIndex node, double heading_rad,
                 TaskPhase phase, NodeIndex goal, double payload_kg = 0.0) {
  world.me = AgvSnapshot{node, kNoNode, heading_rad, AgvActivity::idle, phase, goal};
  DecisionContext ctx;
  ctx.node = node;
  ctx.heading_rad = heading_rad;
  ctx.phase = phase;
  ctx.goal = goal;
  ctx.payload_kg = payload_kg;
  ctx.world = &world;
  return policy.decide(ctx).action;
}

// The corridor's step c -> d at full speed.
Transition move_east(const testing::ScenarioBuilder& s, TaskPhase phase, NodeIndex goal) {
  return Transition{.from = s.at("c"), .to = s.at("d"), .goal = goal, .phase = phase,
                    .action = Action::forward, .speed_mps = 1.0, .duration_s = 1.5, .energy_j = 60.0,
                    .distance_m = 1.5, .reached_goal = s.at("d") == goal};
}

MaddpgPolicyConfig small_policy(double epsilon) {
  MaddpgPolicyConfig c;
  c.epsilon = epsilon;
  c.snapshot_capacity = 4096;  // a few thousand decisions at most
  return c;
}

TEST(MaddpgPolicy, ObservationCarriesTheValidActionsAtTheLearnersMaskRow) {
  const auto s = corridor();
  FrozenWorld world(s.layout);
  MaddpgPolicy policy(s.layout, small_policy(0.0), "maddpg");
  EXPECT_EQ(policy.config().maddpg.mask_row, ObservationBuilder::kMaskRow);
  ObservationBuilder builder(s.layout);
  EXPECT_EQ(builder.dim(), 42);
  world.me = AgvSnapshot{s.at("d"), kNoNode, 0.0, AgvActivity::idle, TaskPhase::loaded, s.at("b")};
  Eigen::VectorXd o(builder.dim());
  builder.build(world, 0, 0.0, o);
  // At the dead end d facing east: backward (to c) and halt.
  EXPECT_EQ(o.segment(ObservationBuilder::kMaskRow, kActionCount),
            (Eigen::VectorXd(5) << 0, 1, 0, 0, 1).finished());
}

TEST(MaddpgPolicy, NeverTakesAnInvalidActionWhetherRandomSampledOrGreedy) {
  const auto s = corridor();
  for (const double epsilon : {1.0, 0.0}) {  // eps-maddpg's random action; the actor's Gumbel sample
    FrozenWorld world(s.layout);
    world.me.node = s.at("d");  // the engine places the AGVs before start_run
    MaddpgPolicy policy(s.layout, small_policy(epsilon), "eps-maddpg");
    policy.start_run(world);
    int backward = 0;
    const int draws = 1000;
    for (int k = 0; k < draws; ++k) {
      const Action a = decide_at(policy, world, s.at("d"), 0.0, TaskPhase::loaded, s.at("b"));
      ASSERT_TRUE(a == Action::backward || a == Action::halt) << to_string(a) << " epsilon " << epsilon;
      backward += a == Action::backward ? 1 : 0;
    }
    // Uniform over the two valid actions: 500 each, give or take 16.
    if (epsilon == 1.0) {
      EXPECT_NEAR(backward, draws / 2, 80);
    }
    policy.set_training(false);
    const Action greedy = decide_at(policy, world, s.at("d"), 0.0, TaskPhase::loaded, s.at("b"));
    EXPECT_TRUE(greedy == Action::backward || greedy == Action::halt) << to_string(greedy);
  }
}

TEST(MaddpgPolicy, RewardCountsThePayloadOfTheTaskNotTheDefault) {
  const auto s = corridor();
  EnergyConfig physical;
  physical.preset = EnergyPreset::physical;  // where payload costs energy
  FrozenWorld world(s.layout, physical);
  const MaddpgPolicyConfig config = small_policy(0.0);
  MaddpgPolicy policy(s.layout, config, "maddpg");
  world.me.node = s.at("c");
  policy.start_run(world);
  const NodeIndex goal = s.at("d");
  decide_at(policy, world, s.at("c"), 0.0, TaskPhase::loaded, goal, 400.0);
  const Transition t = move_east(s, TaskPhase::loaded, goal);
  policy.observe(t);
  RoutePlanner planner(s.layout);
  const std::vector<double> route = planner.distances_to(goal);
  const EnergyModel energy(physical);
  const auto reward_with = [&](double payload_kg) {
    return compute_reward(config.reward, t,
                          make_reward_context(s.layout, t, goal, route, world.motion(), energy, payload_kg))
        .total;
  };
  ASSERT_NE(reward_with(400.0), reward_with(physical.default_payload_kg));
  EXPECT_DOUBLE_EQ(policy.episode_reward(), reward_with(400.0));
}

TEST(MaddpgPolicy, TruncatedEndBootstrapsAndOnlyARealEndIsTerminal) {
  const auto s = corridor();
  for (const bool truncated : {true, false}) {
    FrozenWorld world(s.layout);
    MaddpgPolicy policy(s.layout, small_policy(0.0), "maddpg");
    world.me.node = s.at("c");
    policy.start_run(world);
    decide_at(policy, world, s.at("c"), 0.0, TaskPhase::to_load, s.at("d"));
    Transition t = move_east(s, TaskPhase::to_load, s.at("d"));
    t.episode_done = true;
    t.truncated = truncated;
    world.me.node = s.at("d");
    policy.observe(t);
    ASSERT_NE(policy.experience(), nullptr);
    ASSERT_EQ(policy.experience()->transition_count(0), 1u);
    std::mt19937_64 rng(1);
    EXPECT_EQ(policy.experience()->sample(0, 1, rng).dones[0], truncated ? 0.0f : 1.0f);
  }
}

}  // namespace
}  // namespace agvsim
