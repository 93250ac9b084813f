// ReplayBuffer: ring-buffer overwrite, joint sampling of all agents, seeded
// reproducibility and batch shapes.
#include "agvsim/policies/learning/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace agvsim::learning {
namespace {

// Agent a at step k observes (k, a, a, ...), takes action (k + 0.5 ...), gets
// reward 10k + a and is done on even steps: every field tells which step and
// agent it came from.
std::vector<AgentTransition> joint_step(int step, const ReplayBufferConfig& config) {
  std::vector<AgentTransition> joint;
  for (std::size_t a = 0; a < config.agents.size(); ++a) {
    const AgentSpaceDims dims = config.agents[a];
    AgentTransition t;
    t.observation = Eigen::VectorXd::Constant(dims.observation_dim, static_cast<double>(a));
    t.observation.head(1).setConstant(step);
    t.action = Eigen::VectorXd::Constant(dims.action_dim, step + 0.5);
    t.reward = 10.0 * step + static_cast<double>(a);
    t.next_observation = t.observation.array() + 1.0;
    t.done = step % 2 == 0;
    joint.push_back(t);
  }
  return joint;
}

ReplayBufferConfig two_agents(std::size_t capacity) {
  return ReplayBufferConfig{.capacity = capacity,
                            .agents = {AgentSpaceDims{.observation_dim = 3, .action_dim = 2},
                                       AgentSpaceDims{.observation_dim = 4, .action_dim = 5}}};
}

TEST(ReplayBuffer, GrowsUntilCapacityThenOverwritesTheOldest) {
  const ReplayBufferConfig config = two_agents(4);
  ReplayBuffer buffer(config);
  EXPECT_EQ(buffer.size(), 0u);
  for (int step = 0; step < 3; ++step) buffer.add(joint_step(step, config));
  EXPECT_EQ(buffer.size(), 3u);
  EXPECT_EQ(buffer.next_slot(), 3u);
  for (int step = 3; step < 6; ++step) buffer.add(joint_step(step, config));
  EXPECT_EQ(buffer.size(), 4u);
  EXPECT_EQ(buffer.next_slot(), 2u);

  // Steps 0 and 1 were overwritten by 4 and 5; 2..5 remain.
  std::mt19937_64 rng(1);
  const TransitionBatch batch = buffer.sample(400, rng);
  std::set<double> steps_seen;
  for (Eigen::Index i = 0; i < 400; ++i) steps_seen.insert(batch.agents[0].observations(0, i));
  EXPECT_EQ(steps_seen, (std::set<double>{2.0, 3.0, 4.0, 5.0}));
}

TEST(ReplayBuffer, SamplesOnlyStoredTransitionsBeforeTheFirstWrap) {
  const ReplayBufferConfig config = two_agents(100);
  ReplayBuffer buffer(config);
  for (int step = 0; step < 5; ++step) buffer.add(joint_step(step, config));
  std::mt19937_64 rng(2);
  const TransitionBatch batch = buffer.sample(500, rng);
  for (Eigen::Index index : batch.indices) {
    EXPECT_GE(index, 0);
    EXPECT_LT(index, 5);
  }
  std::set<double> steps_seen;
  for (Eigen::Index i = 0; i < 500; ++i) steps_seen.insert(batch.agents[1].observations(0, i));
  EXPECT_EQ(steps_seen, (std::set<double>{0.0, 1.0, 2.0, 3.0, 4.0}));
}

TEST(ReplayBuffer, EveryAgentGetsTheSameTimeStepInEachColumn) {
  const ReplayBufferConfig config = two_agents(8);
  ReplayBuffer buffer(config);
  for (int step = 0; step < 8; ++step) buffer.add(joint_step(step, config));
  std::mt19937_64 rng(3);
  const TransitionBatch batch = buffer.sample(64, rng);
  for (Eigen::Index i = 0; i < 64; ++i) {
    const double step = batch.agents[0].observations(0, i);
    for (std::size_t a = 0; a < 2; ++a) {
      const AgentBatch& agent = batch.agents[a];
      EXPECT_EQ(agent.observations(0, i), step);
      EXPECT_EQ(agent.observations(1, i), static_cast<double>(a));
      EXPECT_EQ(agent.actions(0, i), step + 0.5);
      EXPECT_EQ(agent.rewards(i), 10.0 * step + static_cast<double>(a));
      EXPECT_EQ(agent.next_observations(0, i), step + 1.0);
      EXPECT_EQ(agent.dones(i), static_cast<int>(step) % 2 == 0 ? 1.0 : 0.0);
    }
  }
}

TEST(ReplayBuffer, BatchShapesFollowTheAgentDimensions) {
  const ReplayBufferConfig config = two_agents(16);
  ReplayBuffer buffer(config);
  for (int step = 0; step < 10; ++step) buffer.add(joint_step(step, config));
  std::mt19937_64 rng(4);
  const TransitionBatch batch = buffer.sample(7, rng);
  ASSERT_EQ(batch.agents.size(), 2u);
  EXPECT_EQ(batch.indices.size(), 7u);
  for (std::size_t a = 0; a < 2; ++a) {
    const AgentSpaceDims dims = config.agents[a];
    const AgentBatch& agent = batch.agents[a];
    EXPECT_EQ(agent.observations.rows(), dims.observation_dim);
    EXPECT_EQ(agent.observations.cols(), 7);
    EXPECT_EQ(agent.actions.rows(), dims.action_dim);
    EXPECT_EQ(agent.actions.cols(), 7);
    EXPECT_EQ(agent.rewards.cols(), 7);
    EXPECT_EQ(agent.next_observations.rows(), dims.observation_dim);
    EXPECT_EQ(agent.next_observations.cols(), 7);
    EXPECT_EQ(agent.dones.cols(), 7);
  }
}

TEST(ReplayBuffer, SameSeedDrawsTheSameBatch) {
  const ReplayBufferConfig config = two_agents(32);
  ReplayBuffer buffer(config);
  for (int step = 0; step < 32; ++step) buffer.add(joint_step(step, config));
  std::mt19937_64 rng_a(99);
  std::mt19937_64 rng_b(99);
  std::mt19937_64 rng_c(100);
  const TransitionBatch a = buffer.sample(16, rng_a);
  const TransitionBatch b = buffer.sample(16, rng_b);
  const TransitionBatch c = buffer.sample(16, rng_c);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.agents[1].observations, b.agents[1].observations);
  EXPECT_NE(a.indices, c.indices);
}

}  // namespace
}  // namespace agvsim::learning
