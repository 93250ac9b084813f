// `train --save FILE` (write_model_file) follows the output rule every other
// agvsim output follows (agvsim/io/atomic_file.hpp, docs/hardening.md): a
// FIFO or device is written through, a link is followed and kept, a link to
// nothing is refused, a replaced file keeps its permission bits.
#include "agvsim/io/model_file.hpp"

#include "agvsim/io/input_error.hpp"

#include "io_test_files.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace agvsim {
namespace {

namespace fs = std::filesystem;

using test::diagnostics_of;
using test::has_diagnostic;
using test::ScratchFolder;

ModelHeader portable_header() {
  ModelHeader h;
  h.policy = "qlearning";
  return h;
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(ModelFileOutput, IntoAFifoWritesThroughToItsReader) {
  ScratchFolder scratch;
  const fs::path fifo = scratch.path("model.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Opened for reading first (without waiting for a writer), so the write
  // neither blocks nor needs a second thread; the model is far below a pipe's buffer.
  const int reader = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(reader, 0);
  write_model_file(fifo.string(), portable_header(), "weights");
  std::string received(4096, '\0');
  const ssize_t got = ::read(reader, received.data(), received.size());
  ::close(reader);
  received.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo))) << "the FIFO was replaced";
  EXPECT_EQ(received.rfind("agvsim-model ", 0), 0U) << "the FIFO's reader got '" << received << "'";
  EXPECT_TRUE(received.ends_with("\nweights"));
}

TEST(ModelFileOutput, ThroughALinkToDevNullLeavesTheLinkAndTheDeviceAlone) {
  ScratchFolder scratch;
  const fs::path link = scratch.path("null.model");
  fs::create_symlink("/dev/null", link);
  write_model_file(link.string(), portable_header(), "weights");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link))) << "the link was replaced by a file";
  EXPECT_TRUE(fs::is_character_file(fs::status("/dev/null")));
}

TEST(ModelFileOutput, ThroughALinkReplacesItsTargetAndKeepsTheLink) {
  ScratchFolder scratch;
  const fs::path target = scratch.write("real.model", "old");
  const fs::path link = scratch.path("q.model");
  fs::create_symlink("real.model", link);
  write_model_file(link.string(), portable_header(), "new");
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link))) << "the link was replaced by a file";
  EXPECT_EQ(read_model_file(target.string()).payload, "new");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(scratch.path())) ++files;
  EXPECT_EQ(files, 2U) << "a temporary was left behind";
}

TEST(ModelFileOutput, ALinkToNothingIsRefusedNamingTheFile) {
  ScratchFolder scratch;
  const fs::path link = scratch.path("q.model");
  fs::create_symlink("missing/real.model", link);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { write_model_file(link.string(), portable_header(), "x"); }),
                             link.string() + ": ", "symbolic link to nothing"));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
}

TEST(ModelFileOutput, ReplacingAModelKeepsItsPermissionBits) {
  ScratchFolder scratch;
  const fs::path path = scratch.write("q.model", "old");
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  write_model_file(path.string(), portable_header(), "new");
  struct stat status {};
  ASSERT_EQ(::stat(path.c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 07777, 0640U);
  EXPECT_TRUE(file_text(path).ends_with("\nnew"));
}

// The command refuses such a path before the first episode, not after hours of training.
class TrainSaveCli : public testing::CliTest {
 protected:
  std::string train_to(const fs::path& model) const {
    const std::string tiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";
    return "train --episodes 1 --layout " + testing::quoted(tiny) + " --tasks " + testing::quoted(tiny + "/tasks.csv") +
           " --save " + testing::quoted(model.string());
  }
};

TEST_F(TrainSaveCli, ALinkToNothingIsRefusedBeforeTraining) {
  const fs::path link = scratch() / "q.model";
  fs::create_symlink("missing/real.model", link);
  const auto run = agvsim(train_to(link));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find(link.string() + ": cannot write the model: it is a symbolic link to nothing"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(run.out.find("training"), std::string::npos) << "it trained first: " << run.out;
}

TEST_F(TrainSaveCli, AFolderIsRefusedBeforeTraining) {
  const fs::path folder = scratch() / "model";
  fs::create_directories(folder);
  const auto run = agvsim(train_to(folder));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find(folder.string() + ": cannot write the model: it is a folder"), std::string::npos) << run.err;
  EXPECT_EQ(run.out.find("training"), std::string::npos) << "it trained first: " << run.out;
}

TEST_F(TrainSaveCli, StandardOutputIsRefusedSinceTrainingPrintsThere) {
  const auto run = agvsim(train_to("-"));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("cannot write the model to standard output"), std::string::npos) << run.err;
}

TEST_F(TrainSaveCli, ALinkToAModelIsFollowedAndKept) {
  const fs::path target = write("real.model", "an older model");
  const fs::path link = scratch() / "q.model";
  fs::create_symlink("real.model", link);
  const auto run = agvsim(train_to(link));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_EQ(read_model_file(target.string()).header.policy, "qlearning");
}

}  // namespace
}  // namespace agvsim
