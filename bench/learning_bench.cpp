// Cost of the MADDPG network machinery at the sizes of the paper's warehouse:
// 30 AGVs, observations of about 40 values, 5 discrete actions, minibatches
// of 1024 (R. Lowe et al., NeurIPS 2017, reference hyper-parameters;
// D. P. Kingma, J. Ba, ICLR 2015 for the optimiser).
#include "agvsim/policies/learning/adam.hpp"
#include "agvsim/policies/learning/gumbel_softmax.hpp"
#include "agvsim/policies/learning/mlp.hpp"
#include "agvsim/policies/learning/parameters.hpp"
#include "agvsim/policies/learning/replay_buffer.hpp"

#include "agvsim/policies/learning/joint_experience.hpp"
#include "agvsim/policies/learning/kernels.hpp"
#include "agvsim/policies/learning/maddpg.hpp"

#include <benchmark/benchmark.h>

#include <optional>
#include <random>
#include <vector>

namespace {

using namespace agvsim::learning;

constexpr Eigen::Index kObservationDim = 40;
constexpr Eigen::Index kActionCount = 5;
constexpr Eigen::Index kAgentCount = 30;
constexpr Eigen::Index kBatchSize = 1024;
constexpr Eigen::Index kCriticInputDim = kAgentCount * (kObservationDim + kActionCount);
constexpr double kMaddpgGradientClip = 0.5;

Eigen::MatrixXf random_batch(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<float> draw(0.0f, 1.0f);
  return Eigen::MatrixXf::NullaryExpr(rows, cols, [&] { return draw(rng); });
}

void BM_ActorForward(benchmark::State& state) {
  std::mt19937_64 rng(1);
  Mlp actor(MlpConfig{.input_dim = kObservationDim, .output_dim = kActionCount}, rng);
  const Eigen::MatrixXf observations = random_batch(kObservationDim, kBatchSize, rng);
  for (auto _ : state) benchmark::DoNotOptimize(actor.predict(observations));
  state.SetItemsProcessed(state.iterations() * kBatchSize);
}
BENCHMARK(BM_ActorForward)->Unit(benchmark::kMicrosecond);

// Acting: one AGV's decision, one observation of 42 numbers (ObservationBuilder
// with 3 neighbours) through the learner's actor, as MaddpgPolicy::decide does.
void BM_ActorForwardOneObservation(benchmark::State& state) {
  constexpr Eigen::Index kObs = 37;
  std::mt19937_64 rng(10);
  const MaddpgLearner learner(kAgentCount, kObs, kActionCount, MaddpgConfig{}, rng);
  const Eigen::MatrixXd observation = random_batch(kObs, 1, rng).cast<double>();
  for (auto _ : state) {
    benchmark::DoNotOptimize(learner.actor_logits(7, observation.cast<float>()));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ActorForwardOneObservation)->Unit(benchmark::kNanosecond);

void BM_ActorGumbelSoftmax(benchmark::State& state) {
  std::mt19937_64 rng(2);
  const Eigen::MatrixXf logits = random_batch(kActionCount, kBatchSize, rng);
  for (auto _ : state) benchmark::DoNotOptimize(gumbel_softmax(logits, 1.0, rng));
  state.SetItemsProcessed(state.iterations() * kBatchSize);
}
BENCHMARK(BM_ActorGumbelSoftmax)->Unit(benchmark::kMicrosecond);

void BM_CriticForwardBackward(benchmark::State& state) {
  std::mt19937_64 rng(3);
  Mlp critic(MlpConfig{.input_dim = kCriticInputDim, .output_dim = 1}, rng);
  const Eigen::MatrixXf joint_input = random_batch(kCriticInputDim, kBatchSize, rng);
  const Eigen::MatrixXf d_q = Eigen::MatrixXf::Constant(1, kBatchSize, 1.0f / static_cast<float>(kBatchSize));
  for (auto _ : state) {
    critic.forward(joint_input);
    benchmark::DoNotOptimize(critic.backward(d_q));
  }
  state.SetItemsProcessed(state.iterations() * kBatchSize);
}
BENCHMARK(BM_CriticForwardBackward)->Unit(benchmark::kMicrosecond);

void BM_CriticClipAndAdamStep(benchmark::State& state) {
  std::mt19937_64 rng(4);
  Mlp critic(MlpConfig{.input_dim = kCriticInputDim, .output_dim = 1}, rng);
  ParameterList gradients;
  for (const Eigen::MatrixXf& block : critic.parameters()) {
    gradients.push_back(random_batch(block.rows(), block.cols(), rng));
  }
  Adam adam(AdamConfig{}, critic.parameters());
  for (auto _ : state) {
    ParameterList clipped = gradients;
    clip_by_global_norm(clipped, kMaddpgGradientClip);
    adam.step(critic.parameters(), clipped);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CriticClipAndAdamStep)->Unit(benchmark::kMicrosecond);

void BM_ReplaySample(benchmark::State& state) {
  // Large enough that samples miss the cache, small enough for a shared machine
  // (30 agents x 87 values x 8 bytes per transition, about 85 MB).
  constexpr std::size_t kCapacity = 4096;
  std::mt19937_64 rng(5);
  ReplayBufferConfig config{.capacity = kCapacity, .agents = {}};
  config.agents.assign(kAgentCount, AgentSpaceDims{.observation_dim = kObservationDim,
                                                   .action_dim = kActionCount});
  agvsim::learning::ReplayBuffer buffer(config);
  std::vector<AgentTransition> joint(kAgentCount,
                                     AgentTransition{.observation = Eigen::VectorXd::Ones(kObservationDim),
                                                     .action = Eigen::VectorXd::Ones(kActionCount),
                                                     .reward = 1.0,
                                                     .next_observation = Eigen::VectorXd::Ones(kObservationDim),
                                                     .done = false});
  for (std::size_t i = 0; i < kCapacity; ++i) buffer.add(joint);
  for (auto _ : state) benchmark::DoNotOptimize(buffer.sample(kBatchSize, rng));
  state.SetItemsProcessed(state.iterations() * kBatchSize);
}
BENCHMARK(BM_ReplaySample)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

// 30 AGVs, observations of 42 numbers (ObservationBuilder with 3 neighbours),
// 4096 snapshots; each agent decides at every agent_stride-th snapshot, its
// transitions running from one of its decisions to the next, as in
// MaddpgPolicy (so most snapshots of a batch are o of one sample and o' of
// another).
void run_full_update(benchmark::State& state, std::size_t agent_stride) {
  constexpr std::size_t kAgents = 30;
  constexpr Eigen::Index kObs = 37, kAct = 5;
  const auto batch_size = static_cast<std::size_t>(state.range(0));
  std::mt19937_64 rng(9);
  agvsim::learning::MaddpgConfig config;
  config.batch_size = batch_size;
  agvsim::learning::MaddpgLearner learner(kAgents, kObs, kAct, config, rng);
  agvsim::learning::JointExperience store({kAgents, kObs, kAct, 4096});
  std::normal_distribution<double> z;
  std::vector<std::optional<std::uint64_t>> last_decision(kAgents);
  for (std::size_t s = 0; s < 4096; ++s) {
    const Eigen::MatrixXd obs = Eigen::MatrixXd::NullaryExpr(kObs, kAgents, [&] { return z(rng); });
    Eigen::MatrixXd act = Eigen::MatrixXd::Zero(kAct, kAgents);
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(kAgents); ++j) {
      act((static_cast<Eigen::Index>(s) + j) % kAct, j) = 1.0;
    }
    const auto id = store.add_snapshot(obs, act);
    for (std::size_t j = 0; j < kAgents; ++j) {
      if ((s + j) % agent_stride != 0) continue;
      if (last_decision[j]) store.add_transition(j, *last_decision[j], id, z(rng), false);
      last_decision[j] = id;
    }
  }
  agvsim::learning::JointBatch batch;
  for (auto _ : state) {
    for (std::size_t i = 0; i < kAgents; ++i) {
      store.sample(i, batch_size, rng, batch);
      benchmark::DoNotOptimize(learner.update(i, batch, rng));
    }
  }
  state.counters["distinct_snapshots"] = static_cast<double>(batch.snapshot_observations.cols());
  // Which kernel variant ran (AGVSIM_ISA pins one: learning/kernels.hpp).
  state.SetLabel(learner.kernel_table().name);
}

}  // namespace

// The whole MADDPG update of a 30-AGV fleet: for every agent one critic
// step and one actor step on a batch from the joint experience. Here each
// agent holds 136 transitions, so a batch repeats them (~137 distinct
// snapshots per batch of 1024).
void BM_MaddpgFullUpdate30Agents(benchmark::State& state) { run_full_update(state, 30); }
BENCHMARK(BM_MaddpgFullUpdate30Agents)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);

// The same with 2048 transitions per agent, as when every agent holds at
// least a batch (MaddpgPolicyConfig::min_transitions): about 1200 distinct
// snapshots per batch of 1024 (of 2048 columns, o and o', without sharing).
void BM_MaddpgFullUpdate30AgentsLargeStore(benchmark::State& state) { run_full_update(state, 2); }
BENCHMARK(BM_MaddpgFullUpdate30AgentsLargeStore)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
