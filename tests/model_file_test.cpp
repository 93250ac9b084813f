// Trained-model files: header + payload round trip, and every way a file can
// fail to fit (another layout, fleet or policy, a newer format, not a model).
#include "agvsim/io/model_file.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"

#include "io_test_files.hpp"
#include "support/scenario_builder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;
using test::ScratchFolder;

const std::string kTiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";

ModelHeader header_for(const Layout& layout, std::size_t agents = 2) {
  ModelHeader h;
  h.policy = "qlearning";
  h.layout_fingerprint = layout_fingerprint(layout);
  h.agents = agents;
  return h;
}

TEST(ModelFile, RoundTripKeepsHeaderAndPayloadByteForByte) {
  ScratchFolder scratch;
  const Layout layout = load_layout(kTiny);
  const std::string path = scratch.path("q.model");
  const std::string payload = std::string("line one\nline two\n\0binary\r\n", 27) + "no newline at the end";
  write_model_file(path, header_for(layout, 7), payload);
  const ModelFile model = read_model_file(path);
  EXPECT_EQ(model.header.policy, "qlearning");
  EXPECT_EQ(model.header.layout_fingerprint, layout_fingerprint(layout));
  EXPECT_EQ(model.header.agents, 7U);
  EXPECT_EQ(model.header.format_version, kModelFormatVersion);
  EXPECT_EQ(model.payload, payload);
  EXPECT_NO_THROW(check_model_fits(model, path, "qlearning", layout, 7));
}

TEST(ModelFile, WritingReplacesAnOlderModelAndLeavesNoTemporaryBehind) {
  ScratchFolder scratch;
  const Layout layout = load_layout(kTiny);
  const std::string path = scratch.path("q.model");
  write_model_file(path, header_for(layout), "old");
  write_model_file(path, header_for(layout), "new");
  EXPECT_EQ(read_model_file(path).payload, "new");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(scratch.path())) ++files;
  EXPECT_EQ(files, 1U);
}

TEST(ModelFile, WritingIntoAMissingFolderIsAnInputErrorNamingTheFile) {
  ScratchFolder scratch;
  const Layout layout = load_layout(kTiny);
  const std::string path = scratch.path("no/such/folder/q.model");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { write_model_file(path, header_for(layout), "x"); }), path,
                             "does not exist"));
}

TEST(LayoutFingerprint, EqualLayoutsAgreeAndAnyChangeShowsUp) {
  const Layout a = load_layout(kTiny);
  const Layout b = load_layout(kTiny);
  EXPECT_EQ(layout_fingerprint(a), layout_fingerprint(b));

  testing::ScenarioBuilder one, moved, wider;
  one.node("A", 0, 0).node("B", 2, 0).edge("A", "B");
  moved.node("A", 0, 0).node("B", 2, 0.5).edge("A", "B");
  wider.node("A", 0, 0).node("B", 2, 0).edge("A", "B", 2);
  EXPECT_NE(layout_fingerprint(one.layout), layout_fingerprint(moved.layout));
  EXPECT_NE(layout_fingerprint(one.layout), layout_fingerprint(wider.layout));
  EXPECT_NE(layout_fingerprint(one.layout), layout_fingerprint(a));
}

TEST(LayoutFingerprint, IsPinnedSoThatSavedModelsStayValid) {
  // Changing how the fingerprint is computed makes every saved model "for
  // another layout"; such a change needs a new model format version.
  EXPECT_EQ(layout_fingerprint(load_layout(kTiny)), 0x2851c31561af9b09ULL);
}

TEST(CheckModelFits, AModelForAnotherLayoutIsAClearError) {
  ScratchFolder scratch;
  const Layout tiny = load_layout(kTiny);
  testing::ScenarioBuilder other;
  other.node("A", 0, 0).park("P", -2, 0).edge("P", "A");
  const std::string path = scratch.path("q.model");
  write_model_file(path, header_for(other.layout), "x");
  const ModelFile model = read_model_file(path);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { check_model_fits(model, path, "qlearning", tiny, 2); }), path,
                             "trained on another layout"));
}

TEST(CheckModelFits, AModelForAnotherFleetSizeIsAClearError) {
  ScratchFolder scratch;
  const Layout layout = load_layout(kTiny);
  const std::string path = scratch.path("q.model");
  write_model_file(path, header_for(layout, 30), "x");
  const ModelFile model = read_model_file(path);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { check_model_fits(model, path, "qlearning", layout, 2); }), path,
                             "trained for 30 AGVs, this scenario has 2"));
}

TEST(CheckModelFits, AModelOfAnotherPolicyIsAClearError) {
  ScratchFolder scratch;
  const Layout layout = load_layout(kTiny);
  const std::string path = scratch.path("q.model");
  write_model_file(path, header_for(layout), "x");
  const ModelFile model = read_model_file(path);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { check_model_fits(model, path, "maddpg", layout, 2); }), path,
                             "trained by policy 'qlearning', not 'maddpg'"));
}

TEST(ReadModelFile, ANewerFormatVersionIsRefused) {
  ScratchFolder scratch;
  const std::string path = scratch.write(
      "new.model", "agvsim-model 3\npolicy qlearning\nlayout_fingerprint 00000000000000ff\nagents 2\n"
                   "payload_bytes 0\npayload_xxh64 ef46db3751d8e999\n");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(path); }), path + ":1: ",
                             "format version 3 is newer than this agvsim reads (version 2)"));
}

TEST(ReadModelFile, AVersionOneFileWithoutADigestStillReads) {
  ScratchFolder scratch;
  const std::string path = scratch.write(
      "old.model", "agvsim-model 1\npolicy qlearning\nlayout_fingerprint 00000000000000ff\nagents 2\n"
                   "payload_bytes 5\nhello");
  const ModelFile model = read_model_file(path);
  EXPECT_EQ(model.header.format_version, 1);
  EXPECT_EQ(model.payload, "hello");
}

TEST(ReadModelFile, AVersionTwoPayloadMustMatchItsDigest) {
  ScratchFolder scratch;
  const std::string header = "agvsim-model 2\npolicy qlearning\nlayout_fingerprint 00000000000000ff\nagents 2\n"
                             "payload_bytes 3\n";
  const std::string good = scratch.write("good.model", header + "payload_xxh64 44bc2cf5ad770999\nabc");
  EXPECT_EQ(read_model_file(good).payload, "abc");
  const std::string bad = scratch.write("bad.model", header + "payload_xxh64 44bc2cf5ad770999\nabd");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(bad); }), bad,
                             "the payload's digest is "));
  const std::string missing = scratch.write("missing.model", header + "abc");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(missing); }), missing + ":6: ",
                             "expected 'payload_xxh64 <value>'"));
}

TEST(ModelPayloadDigest, IsXxh64WithSeedZero) {
  // Published XXH64 values: a change of the digest breaks every saved model.
  EXPECT_EQ(model_payload_digest(""), 0xef46db3751d8e999ULL);
  EXPECT_EQ(model_payload_digest("abc"), 0x44bc2cf5ad770999ULL);
  // Past one 32-byte stripe the four-lane path (the reference library's value).
  EXPECT_EQ(model_payload_digest(std::string(100, 'a')), 0x375041e8b1decfb3ULL);
}

TEST(ReadModelFile, AFileThatIsNotAModelIsRefused) {
  ScratchFolder scratch;
  const std::string path = scratch.write("tasks.csv", "id,type,load,unload\nt1,delivered,A,B\n");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(path); }), path, "not an agvsim model file"));
  const std::string empty = scratch.write("empty.model", "");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(empty); }), empty, "not an agvsim model file"));
}

TEST(ReadModelFile, AMissingFileIsRefused) {
  ScratchFolder scratch;
  const std::string path = scratch.path("missing.model");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(path); }), path, "no such file"));
}

TEST(ReadModelFile, ATruncatedPayloadIsRefused) {
  ScratchFolder scratch;
  const std::string path = scratch.write(
      "cut.model", "agvsim-model 1\npolicy qlearning\nlayout_fingerprint 00000000000000ff\nagents 2\n"
                   "payload_bytes 100\nonly a few bytes");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(path); }), path,
                             "announces 100 payload bytes but the file holds 16"));
}

TEST(ReadModelFile, AMalformedHeaderFieldNamesItsLine) {
  ScratchFolder scratch;
  const std::string path = scratch.write(
      "bad.model", "agvsim-model 1\npolicy qlearning\nlayout_fingerprint 00000000000000ff\nagents two\n"
                   "payload_bytes 0\n");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { read_model_file(path); }), path + ":4: ", "agents"));
}

}  // namespace
}  // namespace agvsim
