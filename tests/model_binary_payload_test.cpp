// Model files with binary payloads (format version 2, docs/learning.md
// "Model files"): every learner saved and loaded through the runner gives
// the same bytes, weights and greedy decisions; version 1 text files still
// load; and each way a binary payload can be wrong is refused with its
// payload offset and what is wrong.
//
// GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// when Eigen vectorises with -march=native (AGVSIM_NATIVE).
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "agvsim/core/simulation.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/model_file.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/learning/maddpg.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/policies/training.hpp"
#include "agvsim/runner/model_files.hpp"

#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;
using test::ScratchFolder;

const std::string kTiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";

struct Tiny {
  Layout layout = load_layout(kTiny);
  std::vector<Task> tasks = load_tasks(kTiny + "/tasks.csv", layout);
};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

LearnerOptions options_for(LearnerActions actions) {
  LearnerOptions options;
  options.actions = actions;
  return options;
}

// A learner trained for two episodes on the tiny layout's two AGVs.
std::unique_ptr<LearningPolicy> trained(const Tiny& tiny, const std::string& name, LearnerActions actions) {
  auto policy = make_learning_policy(name, tiny.layout, 3, options_for(actions));
  TrainingConfig config;
  config.episodes = 2;
  config.max_sim_time_s = 600.0;
  train(tiny.layout, tiny.tasks, SimulationConfig{}, *policy, config);
  policy->set_training(false);
  return policy;
}

RunResult greedy_run(const Tiny& tiny, LearningPolicy& policy) {
  SimulationConfig config;
  config.max_sim_time_s = 600.0;
  Simulation sim(tiny.layout, tiny.tasks, config, policy);
  return sim.run();
}

std::uint64_t read_u64(const std::string& bytes, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  return v;
}

void write_u64(std::string& bytes, std::size_t at, std::uint64_t v) {
  for (std::size_t i = 0; i < 8; ++i) bytes[at + i] = static_cast<char>(v >> (8 * i));
}

TEST(BinaryModelFiles, EveryLearnerLoadsBackWithTheSameBytesWeightsAndDecisions) {
  ScratchFolder scratch;
  const Tiny tiny;
  for (const std::string name : {"qlearning", "maddpg"}) {
    for (const LearnerActions actions : {LearnerActions::route, LearnerActions::paper}) {
      const std::string label = name + "/" + std::string(to_string(actions));
      const auto original = trained(tiny, name, actions);
      const std::string path = scratch.path(name + std::string(to_string(actions)) + ".model");
      save_model(path, name, tiny.layout, *original);
      const ModelFile file = read_model_file(path);
      EXPECT_EQ(file.header.format_version, 2) << label;
      // The payload's text line, then the binary section.
      EXPECT_NE(file.payload.find("\nAGVB"), std::string::npos) << label;

      const auto loaded = load_learner(path, name, tiny.layout, tiny.tasks.size(), 99);
      const std::string again = scratch.path("again.model");
      save_model(again, name, tiny.layout, *loaded);
      EXPECT_EQ(file_bytes(again), file_bytes(path)) << label << ": the weights did not survive bit for bit";

      const RunResult expected = greedy_run(tiny, *original);
      const RunResult got = greedy_run(tiny, *loaded);
      EXPECT_EQ(got.tasks_completed, expected.tasks_completed) << label;
      EXPECT_EQ(got.total_energy_j, expected.total_energy_j) << label;
      EXPECT_EQ(got.makespan_s, expected.makespan_s) << label;
      EXPECT_EQ(got.conflict_count(), expected.conflict_count()) << label;
    }
  }
}

TEST(BinaryModelFiles, AMaddpgLearnerKeepsEveryWeightAndRefusesOtherWidths) {
  learning::MaddpgConfig config;
  config.hidden_dims = {8};
  std::mt19937_64 rng(4);
  learning::MaddpgLearner a(2, 4, 5, config, rng);
  std::stringstream file;
  a.write(file);
  learning::MaddpgLearner b(2, 4, 5, config, rng);
  b.read(file);
  const Eigen::MatrixXf obs = Eigen::MatrixXf::Random(4, 3);
  const Eigen::MatrixXf joint_obs = Eigen::MatrixXf::Random(8, 3);
  const Eigen::MatrixXf joint_act = Eigen::MatrixXf::Random(10, 3);
  for (std::size_t agent = 0; agent < 2; ++agent) {
    EXPECT_EQ(a.actor_logits(agent, obs), b.actor_logits(agent, obs));
    EXPECT_EQ(a.critic_value(agent, joint_obs, joint_act), b.critic_value(agent, joint_obs, joint_act));
  }
  config.hidden_dims = {6};
  learning::MaddpgLearner narrower(2, 4, 5, config, rng);
  std::stringstream again(file.str());
  try {
    narrower.read(again);
    ADD_FAILURE() << "no error";
  } catch (const learning::MlpFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("agent 0 actor: layer widths 4-8-5 in the file, the policy's network has "
                                         "4-6-5"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("payload byte ", 0), 0U) << e.what();
  }
}

TEST(BinaryModelFiles, AVersionOneTextMaddpgLearnerStillLoads) {
  // Version 1: the header line and each network as Mlp::write's text.
  learning::MaddpgConfig config;
  config.hidden_dims = {3};
  std::mt19937_64 rng(8);
  const learning::Mlp actor(learning::MlpConfig{2, 2, {3}}, rng);
  const learning::Mlp critic(learning::MlpConfig{4, 1, {3}}, rng);
  std::stringstream text;
  text << "agvsim-maddpg 1 1 2 2 0\n";
  for (const learning::Mlp* net : {&actor, &critic, &actor, &critic}) net->write(text);
  learning::MaddpgLearner old(1, 2, 2, config, rng);
  old.read(text);
  const Eigen::MatrixXf obs = Eigen::MatrixXf::Random(2, 4);
  EXPECT_TRUE(old.actor_logits(0, obs).isApprox(actor.predict(obs)));
  // Saved again it is binary, and reads back to the same logits.
  std::stringstream binary;
  old.write(binary);
  EXPECT_EQ(binary.str().rfind("agvsim-maddpg 2 1 2 2 0\nAGVB", 0), 0U);
  learning::MaddpgLearner now(1, 2, 2, config, rng);
  now.read(binary);
  EXPECT_EQ(now.actor_logits(0, obs), old.actor_logits(0, obs));
}

TEST(BinaryModelFiles, VersionOneTextQTablesStillLoadAndSaveAsBinary) {
  ScratchFolder scratch;
  const Tiny tiny;
  // As agvsim wrote them before format version 2 (no digest, text payloads).
  const std::string route = scratch.write(
      "route.model", "agvsim-model 1\npolicy qlearning\nlayout_fingerprint 0000000000000000\nagents 0\n"
                     "payload_bytes 99\nagvsim-route-qlearning 1 1 1 3\n2\n5 0.25 0 0 0 0 0 -1.5 3 0 0 0 0 0 2\n"
                     "9 0 0 0 0 0 0 0 1 1 1 1 1 1 1\n");
  const auto from_text = load_learner(route, "qlearning", tiny.layout, 2, 1);
  const std::string binary = scratch.path("binary.model");
  save_model(binary, "qlearning", tiny.layout, *from_text);
  EXPECT_EQ(read_model_file(binary).header.format_version, 2);
  const auto from_binary = load_learner(binary, "qlearning", tiny.layout, 2, 1);
  const std::string again = scratch.path("again.model");
  save_model(again, "qlearning", tiny.layout, *from_binary);
  EXPECT_EQ(file_bytes(again), file_bytes(binary));
  EXPECT_EQ(greedy_run(tiny, *from_binary).total_energy_j, greedy_run(tiny, *from_text).total_energy_j);
}

// A saved route-level Q-table for the refusals below, its payload and where
// its binary section starts.
class BinaryPayloadRefusals : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto policy = trained(tiny_, "qlearning", LearnerActions::route);
    const std::string path = scratch_.path("q.model");
    save_model(path, "qlearning", tiny_.layout, *policy);
    header_ = read_model_file(path).header;
    payload_ = read_model_file(path).payload;
    section_ = payload_.find("AGVB");
    ASSERT_NE(section_, std::string::npos);
    ASSERT_GT(read_u64(payload_, section_ + 16 + 16), 0U) << "an empty table";
  }
  // A model file holding `payload` under a valid header and digest.
  std::string with_payload(const std::string& payload) {
    const std::string path = scratch_.path("edited.model");
    write_model_file(path, header_, payload);
    return path;
  }
  std::vector<std::string> refusals(const std::string& path) {
    return diagnostics_of([&] { (void)load_learner(path, "qlearning", tiny_.layout, 2, 1); });
  }
  // Offsets in the section: its block count, then the first block (the keys).
  std::size_t count_at() const { return section_ + 8; }
  std::size_t first_block() const { return section_ + 16; }

  ScratchFolder scratch_;
  Tiny tiny_;
  ModelHeader header_;
  std::string payload_;
  std::size_t section_ = 0;
};

TEST_F(BinaryPayloadRefusals, ATruncatedFile) {
  const std::string path = with_payload(payload_);
  const std::string bytes = file_bytes(path);
  const std::string cut = scratch_.write("cut.model", bytes.substr(0, bytes.size() - 10));
  EXPECT_TRUE(has_diagnostic(refusals(cut), cut,
                             "announces " + std::to_string(payload_.size()) + " payload bytes but the file holds " +
                                 std::to_string(payload_.size() - 10)));
}

TEST_F(BinaryPayloadRefusals, AFlippedByteInThePayload) {
  std::string bytes = file_bytes(with_payload(payload_));
  bytes[bytes.size() - 3] = static_cast<char>(bytes[bytes.size() - 3] ^ 0x10);
  const std::string path = scratch_.write("flipped.model", bytes);
  EXPECT_TRUE(has_diagnostic(refusals(path), path, "the payload was damaged or edited after it was saved"));
}

TEST_F(BinaryPayloadRefusals, AWrongBlockCount) {
  std::string payload = payload_;
  write_u64(payload, count_at(), 4);
  EXPECT_TRUE(has_diagnostic(refusals(with_payload(payload)), scratch_.path("edited.model"),
                             "payload byte " + std::to_string(count_at()) +
                                 ": the section declares 4 blocks, 1 tables of 3 blocks have 3"));
}

TEST_F(BinaryPayloadRefusals, DataBytesThatDoNotAddUp) {
  std::string payload = payload_;
  const std::size_t bytes_at = first_block() + 24;
  write_u64(payload, bytes_at, read_u64(payload, bytes_at) + 8);
  EXPECT_TRUE(has_diagnostic(refusals(with_payload(payload)), scratch_.path("edited.model"),
                             "payload byte " + std::to_string(first_block()) + ": table 0 keys: 1 x "));
  EXPECT_TRUE(has_diagnostic(refusals(with_payload(payload)), scratch_.path("edited.model"),
                             "bytes, the block declares " + std::to_string(read_u64(payload, bytes_at))));
}

TEST_F(BinaryPayloadRefusals, AShapeThatDoesNotMatchTheTable) {
  // The values block (after the keys) declared as 6 rows: a table has 7 actions.
  std::string payload = payload_;
  const std::size_t entries = read_u64(payload, first_block() + 16);
  const std::size_t values = first_block() + 32 + 8 * entries;
  write_u64(payload, values + 8, 6);
  write_u64(payload, values + 16, entries);
  write_u64(payload, values + 24, 6 * entries * 8);
  EXPECT_TRUE(has_diagnostic(refusals(with_payload(payload)), scratch_.path("edited.model"),
                             "payload byte " + std::to_string(values) + ": table 0 values: shape 6 x " +
                                 std::to_string(entries) + " where the model has 7 x " + std::to_string(entries)));
}

TEST_F(BinaryPayloadRefusals, ANumberThatIsNotFinite) {
  std::string payload = payload_;
  const std::size_t entries = read_u64(payload, first_block() + 16);
  const std::size_t values = first_block() + 32 + 8 * entries;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t bits = 0;
  std::memcpy(&bits, &nan, sizeof bits);
  write_u64(payload, values + 32, bits);
  EXPECT_TRUE(has_diagnostic(refusals(with_payload(payload)), scratch_.path("edited.model"),
                             "payload byte " + std::to_string(values + 32) +
                                 ": table 0 values: element (0, 0) is not a finite number"));
}

TEST_F(BinaryPayloadRefusals, BytesAfterTheLastBlock) {
  EXPECT_TRUE(has_diagnostic(refusals(with_payload(payload_ + "xy")), scratch_.path("edited.model"),
                             "payload byte " + std::to_string(payload_.size()) + ": 2 bytes after the last block"));
}

TEST_F(BinaryPayloadRefusals, VersionsFromTheFuture) {
  std::string payload = payload_;
  ASSERT_EQ(payload.rfind("agvsim-route-qlearning 2 ", 0), 0U);
  payload[std::strlen("agvsim-route-qlearning ")] = '3';
  EXPECT_TRUE(has_diagnostic(refusals(with_payload(payload)), scratch_.path("edited.model"),
                             "route Q-table format version 3 is newer than this agvsim reads (1 to 2)"));
  std::string file = file_bytes(with_payload(payload_));
  file[std::strlen("agvsim-model ")] = '3';
  const std::string future = scratch_.write("future.model", file);
  EXPECT_TRUE(has_diagnostic(refusals(future), future + ":1: ",
                             "model format version 3 is newer than this agvsim reads (version 2)"));
}

}  // namespace
}  // namespace agvsim
