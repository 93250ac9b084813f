// The learners' kernel variants (learning/kernels.hpp): each one this CPU
// runs computes what the baseline does, up to the rounding of fused
// multiply-adds and reordered sums, and the choice of variant follows the
// CPU and AGVSIM_ISA.
#include "agvsim/policies/learning/joint_experience.hpp"
#include "agvsim/policies/learning/kernels.hpp"
#include "agvsim/policies/learning/maddpg.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace kernels = learning::kernels;

Eigen::MatrixXf random_matrix(Eigen::Index rows, Eigen::Index cols, std::mt19937_64& rng) {
  std::normal_distribution<float> z;
  return Eigen::MatrixXf::NullaryExpr(rows, cols, [&] { return z(rng); });
}

kernels::ConstView view(const Eigen::MatrixXf& m) { return {m.data(), m.rows(), m.cols(), m.rows()}; }
kernels::View view(Eigen::MatrixXf& m) { return {m.data(), m.rows(), m.cols(), m.rows()}; }

// Relative to the largest entry: a product's rounding scales with it.
void expect_close(const Eigen::MatrixXf& actual, const Eigen::MatrixXf& expected, const std::string& what) {
  ASSERT_EQ(actual.rows(), expected.rows()) << what;
  ASSERT_EQ(actual.cols(), expected.cols()) << what;
  const float scale = std::max(1.0f, expected.cwiseAbs().maxCoeff());
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), 1e-5f * scale) << what;
}

TEST(LearningKernels, TheBaselineIsAlwaysThereAndSelectedIsOneTheCpuRuns) {
  const std::vector<const kernels::Table*> variants = kernels::available();
  ASSERT_FALSE(variants.empty());
  EXPECT_EQ(variants.front()->isa, kernels::Isa::x86_64);
  const kernels::Table& chosen = kernels::selected();
  EXPECT_TRUE(kernels::supported(chosen.isa)) << chosen.name;
  EXPECT_NE(std::find(variants.begin(), variants.end(), &chosen), variants.end());
  // Unpinned, the widest the CPU runs.
  EXPECT_EQ(&kernels::choose(nullptr), variants.back());
  EXPECT_EQ(&kernels::choose(""), variants.back());
  for (const kernels::Table* t : variants) EXPECT_EQ(kernels::built(t->isa), t);
}

TEST(LearningKernels, AgvsimIsaPinsTheVariantAndRefusesWhatItCannotRun) {
  for (const kernels::Isa isa : {kernels::Isa::x86_64, kernels::Isa::x86_64_v3, kernels::Isa::x86_64_v4}) {
    const char* name = kernels::isa_name(isa);
    EXPECT_EQ(kernels::parse_isa(name), isa);
    if (kernels::supported(isa)) {
      EXPECT_EQ(&kernels::choose(name), kernels::built(isa)) << name;
    } else {
      EXPECT_THROW(kernels::choose(name), std::runtime_error) << name;
    }
  }
  EXPECT_THROW(kernels::choose("avx9000"), std::runtime_error);
  EXPECT_FALSE(kernels::parse_isa("x86-64-v2"));
}

TEST(LearningKernels, EveryVariantMultipliesAsTheBaselineDoes) {
  const kernels::Table& base = *kernels::built(kernels::Isa::x86_64);
  std::mt19937_64 rng(1);
  // Odd sizes, so no variant gets only whole vectors.
  const Eigen::MatrixXf a = random_matrix(37, 53, rng);
  const Eigen::MatrixXf b = random_matrix(53, 29, rng);
  const Eigen::MatrixXf bt = b.transpose();
  const Eigen::MatrixXf at = a.transpose();
  const Eigen::MatrixXf start = random_matrix(37, 29, rng);
  const Eigen::MatrixXf expected = a * b;
  for (const kernels::Table* k : kernels::available()) {
    const std::string name = k->name;
    Eigen::MatrixXf c(37, 29);
    k->multiply(view(a), false, view(b), false, view(c), false);
    expect_close(c, expected, name + " a b");
    k->multiply(view(at), true, view(b), false, view(c), false);
    expect_close(c, expected, name + " a^T^T b");
    k->multiply(view(a), false, view(bt), true, view(c), false);
    expect_close(c, expected, name + " a b^T^T");
    k->multiply(view(at), true, view(bt), true, view(c), false);
    expect_close(c, expected, name + " both transposed");
    c = start;
    k->multiply(view(a), false, view(b), false, view(c), true);
    expect_close(c, start + expected, name + " accumulated");
    // A block of columns of a wider matrix: its stride is the parent's rows.
    Eigen::MatrixXf wide = Eigen::MatrixXf::Zero(40, 31);
    k->multiply(view(a), false, view(b), false, {wide.data() + 2, 37, 29, 40}, false);
    expect_close(wide.block(2, 0, 37, 29), expected, name + " strided");
    Eigen::MatrixXf from_base(37, 29);
    base.multiply(view(a), false, view(b), false, view(from_base), false);
    expect_close(c - start, from_base, name + " against the baseline");
  }
}

TEST(LearningKernels, OneHotGatherAndScatterEqualTheDenseProducts) {
  constexpr kernels::Index kBlocks = 4, kWidth = 5, kColumns = 23;
  std::mt19937_64 rng(2);
  const Eigen::MatrixXf w = random_matrix(19, kBlocks * kWidth, rng);
  const Eigen::MatrixXf delta = random_matrix(19, kColumns, rng);
  std::vector<std::int32_t> one_hot(kBlocks * kColumns);
  Eigen::MatrixXf dense = Eigen::MatrixXf::Zero(kBlocks * kWidth, kColumns);
  for (kernels::Index c = 0; c < kColumns; ++c) {
    for (kernels::Index g = 0; g < kBlocks; ++g) {
      // Every third block is all zero (an agent without an action yet).
      const std::int32_t index = (c + g) % 3 == 0 ? -1 : static_cast<std::int32_t>((c * 7 + g) % kWidth);
      one_hot[static_cast<std::size_t>(c * kBlocks + g)] = index;
      if (index >= 0) dense(g * kWidth + index, c) = 1.0f;
    }
  }
  const Eigen::MatrixXf start = random_matrix(19, kColumns, rng);
  for (const kernels::Table* k : kernels::available()) {
    Eigen::MatrixXf out = start;
    k->add_one_hot_product(view(w), one_hot.data(), kBlocks, kWidth, view(out));
    expect_close(out, start + w * dense, std::string(k->name) + " gather");
    Eigen::MatrixXf dw = random_matrix(19, kBlocks * kWidth, rng);
    const Eigen::MatrixXf dw_start = dw;
    k->one_hot_outer_product(view(delta), one_hot.data(), kBlocks, kWidth, view(dw), false);
    expect_close(dw, delta * dense.transpose(), std::string(k->name) + " scatter");
    dw = dw_start;
    k->one_hot_outer_product(view(delta), one_hot.data(), kBlocks, kWidth, view(dw), true);
    expect_close(dw, dw_start + delta * dense.transpose(), std::string(k->name) + " scatter-add");
  }
}

TEST(LearningKernels, EveryVariantTakesTheBaselinesAdamStep) {
  std::mt19937_64 rng(3);
  const Eigen::MatrixXf theta = random_matrix(1, 1001, rng);
  const Eigen::MatrixXf m = random_matrix(1, 1001, rng);
  const Eigen::MatrixXf v = random_matrix(1, 1001, rng).cwiseAbs();
  const Eigen::MatrixXf g = random_matrix(1, 1001, rng);
  const kernels::AdamStep step{0.9f, 0.999f, 0.01f, 1e-8f, 0.19f, 0.002f};
  const auto run = [&](const kernels::Table& k) {
    Eigen::MatrixXf t = theta, mm = m, vv = v;
    k.adam_step(t.data(), mm.data(), vv.data(), g.data(), t.size(), step);
    return t;
  };
  const Eigen::MatrixXf expected = run(*kernels::built(kernels::Isa::x86_64));
  EXPECT_GT((expected - theta).cwiseAbs().minCoeff(), 0.0f);
  for (const kernels::Table* k : kernels::available()) expect_close(run(*k), expected, k->name);
}

// Every number of a written model, in order.
std::vector<double> model_numbers(const learning::MaddpgLearner& learner) {
  std::stringstream text;
  learner.write(text);
  std::vector<double> out;
  std::string token;
  while (text >> token) {
    char* end = nullptr;
    const double value = std::strtod(token.c_str(), &end);
    if (end != token.c_str() && *end == '\0') out.push_back(value);
  }
  return out;
}

TEST(LearningKernels, EveryVariantGivesTheBaselinesMaddpgUpdate) {
  // A store like the learner's own (one-hot actions: the gather path), a
  // few agents, a batch that repeats snapshots.
  constexpr std::size_t kAgents = 3;
  constexpr Eigen::Index kObs = 6, kAct = 5;
  learning::JointExperience store({kAgents, kObs, kAct, 64});
  std::mt19937_64 rng(4);
  std::normal_distribution<double> z;
  std::vector<learning::JointExperience::SnapshotId> ids;
  for (int s = 0; s < 40; ++s) {
    const Eigen::MatrixXd obs = Eigen::MatrixXd::NullaryExpr(kObs, kAgents, [&] { return z(rng); });
    Eigen::MatrixXd act = Eigen::MatrixXd::Zero(kAct, kAgents);
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(kAgents); ++j) act((s + 2 * j) % kAct, j) = 1.0;
    ids.push_back(store.add_snapshot(obs, act));
  }
  for (std::size_t t = 0; t + 1 < ids.size(); ++t) store.add_transition(1, ids[t], ids[t + 1], z(rng), t == 9);
  const learning::JointBatch batch = store.sample(1, 128, rng);
  ASSERT_FALSE(batch.snapshot_action_indices.empty());

  const auto update_with = [&](kernels::Isa isa) {
    learning::MaddpgConfig config;
    config.kernel_isa = isa;
    std::mt19937_64 init(5), draw(6);
    learning::MaddpgLearner learner(kAgents, kObs, kAct, config, init);
    EXPECT_EQ(learner.kernel_table().isa, isa);
    const learning::MaddpgUpdateStats stats = learner.update(1, batch, draw);
    return std::pair{stats, model_numbers(learner)};
  };
  const auto [base_stats, base] = update_with(kernels::Isa::x86_64);
  for (const kernels::Table* k : kernels::available()) {
    const auto [stats, numbers] = update_with(k->isa);
    EXPECT_NEAR(stats.critic_loss, base_stats.critic_loss, 1e-5 * (1.0 + base_stats.critic_loss)) << k->name;
    EXPECT_NEAR(stats.actor_loss, base_stats.actor_loss, 1e-5 * (1.0 + std::abs(base_stats.actor_loss)))
        << k->name;
    ASSERT_EQ(numbers.size(), base.size()) << k->name;
    double worst = 0.0;
    for (std::size_t p = 0; p < base.size(); ++p) {
      worst = std::max(worst, std::abs(numbers[p] - base[p]) / (1.0 + std::abs(base[p])));
    }
    EXPECT_LE(worst, 1e-5) << k->name;
  }
}

TEST(LearningKernels, AnIsaTheCpuLacksIsRefusedByTheLearner) {
  for (const kernels::Isa isa : {kernels::Isa::x86_64_v3, kernels::Isa::x86_64_v4}) {
    if (kernels::supported(isa)) continue;
    learning::MaddpgConfig config;
    config.kernel_isa = isa;
    std::mt19937_64 rng(7);
    EXPECT_THROW(learning::MaddpgLearner(2, 3, 5, config, rng), std::runtime_error);
  }
}

}  // namespace
}  // namespace agvsim
