// `train --save FILE` (write_model_file) follows the output rule every other
// agvsim output follows (agvsim/io/atomic_file.hpp, docs/hardening.md): a
// FIFO or device is written through, a link is followed and kept, a link to
// nothing is refused, a replaced file keeps its permission bits.
#include "agvsim/io/model_file.hpp"

#include "agvsim/io/input_error.hpp"

#include "io_test_files.hpp"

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

}  // namespace
}  // namespace agvsim
