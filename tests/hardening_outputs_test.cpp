// Issue 18, findings 1, 4, 5 and 6: what the program writes, and where, when
// the output is not a plain file, the file-size limit is low, the store is
// read-only, or a number on the command line is not a number.
// AGVSIM_CLI_UNDER_TEST, when set, names another agvsim binary to run (to
// show these tests failing on an older build).
#include "support/cli_runner.hpp"

#include "agvsim/io/result_store.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using agvsim::testing::quoted;
using agvsim::testing::read_text;

const std::string kSource = AGVSIM_SOURCE_DIR;
const std::string kPaper = kSource + "/data/paper";
const std::string kTiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";

std::string program() {
  const char* other = std::getenv("AGVSIM_CLI_UNDER_TEST");
  // The time limit keeps an older build that hangs (a FIFO nobody writes, a
  // NaN time limit) from hanging the test.
  return "timeout 120 " + quoted(other != nullptr ? other : AGVSIM_CLI_PATH);
}

bool no_partial_file_in(const fs::path& folder) {
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().filename().string().find(".partial") != std::string::npos) return false;
  }
  return true;
}

class HardeningOutputs : public agvsim::testing::CliTest {
 protected:
  agvsim::testing::CliRun run(const std::string& arguments) const { return shell(program() + " " + arguments); }
  std::string render_to(const fs::path& output) const {
    return "layout render " + quoted(kPaper) + " -o " + quoted(output.string());
  }
};

// Finding 1: a FIFO's reader gets the map and the FIFO stays a FIFO.
TEST_F(HardeningOutputs, RenderIntoAFifoWritesThroughToItsReader) {
  const fs::path fifo = scratch() / "map.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path received = scratch() / "received.svg";
  const auto rendered = shell("timeout 60 cat " + quoted(fifo.string()) + " > " + quoted(received.string()) + " & " +
                              program() + " " + render_to(fifo) + "; status=$?; wait; exit $status");
  ASSERT_EQ(rendered.exit_code, 0) << rendered.err;
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo))) << "the FIFO was replaced";
  EXPECT_NE(read_text(received).find("</svg>"), std::string::npos) << "the FIFO's reader got nothing";
  EXPECT_TRUE(no_partial_file_in(scratch()));
}

// Finding 1: a link to a device is written through; the link and the device stay.
TEST_F(HardeningOutputs, RenderThroughALinkToDevNullLeavesBothAlone) {
  const fs::path link = scratch() / "null.svg";
  fs::create_symlink("/dev/null", link);
  const auto rendered = run(render_to(link));
  ASSERT_EQ(rendered.exit_code, 0) << rendered.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link))) << "the link was replaced by a file";
  EXPECT_TRUE(fs::is_character_file(fs::status("/dev/null")));
}

// Finding 1: a link to a regular file is followed: the file is replaced, the link kept.
TEST_F(HardeningOutputs, RenderThroughALinkReplacesItsTargetAndKeepsTheLink) {
  const fs::path target = scratch() / "real.svg";
  std::ofstream(target) << "old";
  const fs::path link = scratch() / "map.svg";
  fs::create_symlink("real.svg", link);
  const auto rendered = run(render_to(link));
  ASSERT_EQ(rendered.exit_code, 0) << rendered.err;
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  EXPECT_NE(read_text(target).find("</svg>"), std::string::npos);
  EXPECT_TRUE(no_partial_file_in(scratch()));
}

// Finding 1: "-" is standard output; the "wrote" line goes to stderr.
TEST_F(HardeningOutputs, RenderToDashWritesTheMapToStandardOutput) {
  const auto rendered = run(render_to("-"));
  ASSERT_EQ(rendered.exit_code, 0) << rendered.err;
  EXPECT_EQ(rendered.out.rfind("<?xml", 0), 0U) << rendered.out.substr(0, 80);
  EXPECT_NE(rendered.out.find("</svg>"), std::string::npos);
  EXPECT_NE(rendered.err.find("wrote -"), std::string::npos) << rendered.err;
  EXPECT_FALSE(fs::exists(scratch() / "-"));
}

// Finding 4: past `ulimit -f` the write fails with a message, not SIGXFSZ (exit 153).
TEST_F(HardeningOutputs, RenderPastTheFileSizeLimitFailsWithAMessageAndLeavesNoTemporary) {
  const fs::path map = scratch() / "paper.svg";
  const auto rendered = shell("ulimit -f 16; " + program() + " " + render_to(map));
  EXPECT_EQ(rendered.exit_code, 1) << rendered.err;
  EXPECT_NE(rendered.err.find("File too large"), std::string::npos) << rendered.err;
  EXPECT_TRUE(no_partial_file_in(scratch()));
}

TEST_F(HardeningOutputs, SimulatePastTheFileSizeLimitNamesTheStore) {
  const fs::path db = scratch() / "r.sqlite";
  const auto simulated = shell("ulimit -f 64; " + program() + " simulate --trace --db " + quoted(db.string()));
  EXPECT_EQ(simulated.exit_code, 1) << simulated.out << simulated.err;
  EXPECT_NE(simulated.err.find(db.string()), std::string::npos) << simulated.err;
}

// Finding 4: a model that cannot be saved leaves its training run "failed", not "running".
TEST_F(HardeningOutputs, AFailedModelSaveMarksTheTrainingRunFailed) {
  // /dev/full takes the path check (a device is written through) and fails
  // the write itself (ENOSPC), as a full disk would, after the training; a
  // path refused outright (a folder, a link to nothing) is refused before it.
  if (!fs::is_character_file("/dev/full")) GTEST_SKIP() << "no /dev/full";
  const fs::path db = scratch() / "t.sqlite";
  const auto trained = run("train --episodes 1 --layout " + quoted(kTiny) + " --tasks " + quoted(kTiny + "/tasks.csv") +
                           " --db " + quoted(db.string()) + " --save /dev/full");
  EXPECT_EQ(trained.exit_code, 1) << trained.out << trained.err;
  EXPECT_NE(trained.err.find("/dev/full: cannot write the model"), std::string::npos) << trained.err;
  const agvsim::ResultStore store(db.string());
  const auto rows = store.query("SELECT status FROM training_runs");
  ASSERT_EQ(rows.size(), 1U);
  EXPECT_EQ(rows[0][0], "failed");
}

// Finding 5: report and replay of a store in a read-only folder, as a user
// without write access (root writes anywhere, so the commands run as nobody).
class HardeningReadOnlyStore : public HardeningOutputs {
 protected:
  void SetUp() override {
    HardeningOutputs::SetUp();
    folder_ = scratch() / "ro";
    fs::create_directories(folder_);
    const auto simulated = run("simulate --trace --db " + quoted(db().string()));
    ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
    out_ = scratch() / "out";
    fs::create_directories(out_);
    fs::permissions(out_, fs::perms::all);
    fs::permissions(scratch(), fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec);
  }
  void TearDown() override {
    fs::permissions(folder_, fs::perms::owner_all);
    HardeningOutputs::TearDown();
  }
  fs::path db() const { return folder_ / "r.sqlite"; }
  void make_folder_read_only() const {
    fs::permissions(folder_, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                 fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  }
  agvsim::testing::CliRun run_unprivileged(const std::string& arguments) const {
    const std::string as_nobody = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
    return shell(as_nobody + program() + " " + arguments);
  }
  fs::path folder_, out_;
};

TEST_F(HardeningReadOnlyStore, ReportAndReplayReadAStoreInAReadOnlyFolder) {
  make_folder_read_only();
  const auto reported = run_unprivileged("report --db " + quoted(db().string()));
  EXPECT_EQ(reported.exit_code, 0) << reported.err;
  EXPECT_NE(reported.out.find("paper/tasks"), std::string::npos) << reported.out;
  const fs::path page = out_ / "run.html";
  const auto replayed = run_unprivileged("replay --db " + quoted(db().string()) + " --run 1 -o " + quoted(page.string()));
  EXPECT_EQ(replayed.exit_code, 0) << replayed.err;
  EXPECT_TRUE(fs::exists(page));
  EXPECT_EQ(fs::directory_iterator(folder_)->path().filename(), "r.sqlite") << "nothing may be created";
}

TEST_F(HardeningReadOnlyStore, AWriteAheadLogThatCannotBeIndexedIsRefusedClearly) {
  std::ofstream(folder_ / "r.sqlite-wal") << "runs only in the log";
  make_folder_read_only();
  const auto reported = run_unprivileged("report --db " + quoted(db().string()));
  EXPECT_EQ(reported.exit_code, 1) << reported.out;
  EXPECT_NE(reported.err.find("write-ahead log"), std::string::npos) << reported.err;
}

// Finding 6: every number checked, the option named.
TEST_F(HardeningOutputs, NumbersThatAreNotNumbersAreRefusedNamingTheOption) {
  struct Case {
    std::string arguments;
    std::string option;
  };
  const fs::path map = scratch() / "map.svg";
  const Case cases[] = {
      {"simulate --max-sim-time nan", "--max-sim-time"},
      {"simulate --max-sim-time inf", "--max-sim-time"},
      {"simulate --max-sim-time -5", "--max-sim-time"},
      {render_to(map) + " --scale nan", "--scale"},
      {render_to(map) + " --scale 1e308", "--scale"},
      {"replay --db x.sqlite --run 99999999999999999999 -o x.html", "--run"},
      {"orders generate --hours nan --rate 10 -o " + quoted((scratch() / "o.csv").string()), "--hours"},
      {"simulate --seed 99999999999999999999", "--seed"},
  };
  for (const Case& c : cases) {
    const auto refused = run(c.arguments);
    EXPECT_EQ(refused.exit_code, 2) << c.arguments << "\n" << refused.err;
    EXPECT_NE(refused.err.find(c.option), std::string::npos) << c.arguments << "\n" << refused.err;
  }
  EXPECT_FALSE(fs::exists(map)) << "an SVG was written with a scale that is not a number";
}

}  // namespace
