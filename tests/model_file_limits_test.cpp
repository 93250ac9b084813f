// Model files whose counts would allocate far more than the file holds
// (issue 18, finding 3): every count is checked against a limit and the
// bytes left before anything is allocated for it. The process runs under a
// 1 GiB address-space limit (not under ASan, which reserves terabytes), so
// a reader that allocates first fails these tests with bad_alloc rather than
// taking the machine's memory.
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/model_file.hpp"
#include "agvsim/policies/learning/mlp.hpp"
#include "agvsim/runner/model_files.hpp"

#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <chrono>
#include <sstream>
#include <string>

#if defined(__SANITIZE_ADDRESS__)
#define AGVSIM_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define AGVSIM_UNDER_ASAN 1
#endif
#endif

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;
using test::ScratchFolder;

const std::string kTiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";

class ModelFileLimits : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
#ifndef AGVSIM_UNDER_ASAN
    const rlim_t one_gib = rlim_t{1} << 30;
    rlimit limit{};
    ::getrlimit(RLIMIT_AS, &limit);
    if (limit.rlim_cur == RLIM_INFINITY || limit.rlim_cur > one_gib) {
      limit.rlim_cur = one_gib;
      ::setrlimit(RLIMIT_AS, &limit);
    }
#endif
  }

  // A model file for the tiny layout's 2 AGVs holding `payload`.
  std::string model(const std::string& policy, const std::string& payload, std::size_t header_agents = 2) {
    ModelHeader header;
    header.policy = policy;
    header.layout_fingerprint = layout_fingerprint(layout_);
    header.agents = header_agents;
    const std::string path = scratch_.path(policy + ".model");
    write_model_file(path, header, payload);
    return path;
  }

  static std::string padding(std::size_t bytes) {
    std::string text;
    while (text.size() + 2 <= bytes) text += "0\n";
    return text;
  }

  ScratchFolder scratch_;
  Layout layout_ = load_layout(kTiny);
};

double seconds_of(const std::function<void()>& action) {
  const auto start = std::chrono::steady_clock::now();
  try {
    action();
  } catch (...) {
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST_F(ModelFileLimits, QTableClaimingTenToTheEightAgentsIsRefusedBeforeAllocating) {
  // The file of the issue: 10.7 KB whose payload claims 10^8 agents (5.4 GB and 33 s before).
  const std::string path = model("qlearning", "agvsim-qtables 1 100000000 0\n" + padding(10700));
  EXPECT_LT(std::filesystem::file_size(path), 11000U);
  const auto diagnostics = diagnostics_of([&] { load_learner(path, "qlearning", layout_, 2, 1); });
  EXPECT_TRUE(has_diagnostic(diagnostics, path, "agents 100000000 is more than the limit of 10000"));
  EXPECT_LT(seconds_of([&] { load_learner(path, "qlearning", layout_, 2, 1); }), 1.0);
}

TEST_F(ModelFileLimits, QTableClaimingMoreAgentsThanItsBytesHoldIsRefused) {
  const std::string path = model("qlearning", "agvsim-qtables 1 9000 0\n" + padding(1000));
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_learner(path, "qlearning", layout_, 2, 1); }), path,
                             "agents 9000 cannot fit in the"));
}

TEST_F(ModelFileLimits, QTableEntriesBeyondTheBytesLeftAreRefused) {
  const std::string path = model("qlearning", "agvsim-qtables 1 2 0\n4000000000000\n1 0 0 0 0\n0\n");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_learner(path, "qlearning", layout_, 2, 1); }), path,
                             "Q-table entries 4000000000000 cannot fit"));
}

TEST_F(ModelFileLimits, RouteQTableCountIsCheckedToo) {
  const std::string path = model("qlearning", "agvsim-route-qlearning 1 0 100000000 0\n" + padding(1000));
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_learner(path, "qlearning", layout_, 2, 1); }), path,
                             "tables 100000000 is more than the limit"));
}

TEST_F(ModelFileLimits, HeaderClaimingTooManyAgentsIsRefusedAtItsLine) {
  const std::string path = model("qlearning", "x", 100000000);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(path); }), path + ":4: ",
                             "agents 100000000 is more than the limit of 10000"));
}

TEST_F(ModelFileLimits, MlpClaimingThreeHundredMillionLayersIsRefusedBeforeAllocating) {
  // 3e8 layer widths took 2.35 GB before the stream was found short.
  std::istringstream stream("agvsim-mlp 1 300000000 4 4 4\n" + padding(4000));
  try {
    (void)learning::read_mlp<float>(stream);
    ADD_FAILURE() << "no error";
  } catch (const learning::MlpFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("layer count 300000000 is more than the limit of 64"), std::string::npos)
        << e.what();
  }
}

TEST_F(ModelFileLimits, MlpWhoseWeightsCannotFitIsRefusedBeforeAllocating) {
  std::istringstream wide("agvsim-mlp 1 2 1000000 1000\n" + padding(4000));
  EXPECT_THROW((void)learning::read_mlp<float>(wide), learning::MlpFormatError);
  std::istringstream too_wide("agvsim-mlp 1 2 100000000 1\n");
  try {
    (void)learning::read_mlp<float>(too_wide);
    ADD_FAILURE() << "no error";
  } catch (const learning::MlpFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("layer width 100000000 is more than the limit"), std::string::npos)
        << e.what();
  }
}

TEST_F(ModelFileLimits, MaddpgFileWithThreeHundredMillionLayersIsRefused) {
  const std::string path = model("maddpg", "agvsim-maddpg 1 2 1 1 0\nagvsim-mlp 1 300000000\n" + padding(10000));
  const auto diagnostics = diagnostics_of([&] { load_learner(path, "maddpg", layout_, 2, 1); });
  ASSERT_FALSE(diagnostics.empty());
  EXPECT_TRUE(has_diagnostic(diagnostics, path, "the maddpg parameters cannot be read"));
}

TEST_F(ModelFileLimits, MaddpgClaimingThousandsOfAgentsInAFewBytesIsRefused) {
  const std::string path = model("maddpg", "agvsim-maddpg 1 5000 1 1 0\n" + padding(10000));
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_learner(path, "maddpg", layout_, 2, 1); }), path,
                             "cannot fit in the"));
  EXPECT_LT(seconds_of([&] { load_learner(path, "maddpg", layout_, 2, 1); }), 1.0);
}

TEST_F(ModelFileLimits, RouteMaddpgLearnerCountIsChecked) {
  const std::string path = model("maddpg", "agvsim-route-maddpg 1 0 9000\n" + padding(10000));
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_learner(path, "maddpg", layout_, 2, 1); }), path,
                             "learners 9000 cannot fit"));
}

}  // namespace
}  // namespace agvsim
