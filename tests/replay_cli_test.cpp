// `agvsim replay` as a user runs it: the page written, and every way it
// refuses (no trace, no such run, no such store, a layout that is gone).
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using agvsim::testing::quoted;
using agvsim::testing::read_text;

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

class ReplayCli : public agvsim::testing::CliTest {
 protected:
  std::string db() const { return quoted(path("runs.sqlite")); }
  void simulate(const std::string& options) const {
    const auto run = agvsim("simulate --db " + db() + " " + options);
    ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  }
};

TEST_F(ReplayCli, WritesTheRunAsOneHtmlPage) {
  simulate("--trace --policy reserve");
  const auto run = agvsim("replay --db " + db() + " --run 1 -o " + quoted(path("run.html")));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("run 1 (reserve, 30 AGVs"), std::string::npos) << run.out;
  const std::string page = read_text(path("run.html"));
  EXPECT_TRUE(page.starts_with("<!DOCTYPE html>"));
  EXPECT_NE(page.find("agvsim replay: run 1 (reserve)"), std::string::npos);
  EXPECT_NE(page.find("\"policy\":\"reserve\""), std::string::npos);
}

TEST_F(ReplayCli, ARunStoredWithoutTraceIsAnErrorThatSaysToUseTrace) {
  simulate("");
  const auto run = agvsim("replay --db " + db() + " --run 1 -o " + quoted(path("run.html")));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("without its trace"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("--trace"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(path("run.html")));
}

TEST_F(ReplayCli, AMissingRunIdIsAnError) {
  simulate("--trace");
  const auto run = agvsim("replay --db " + db() + " --run 5 -o " + quoted(path("run.html")));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("no run 5"), std::string::npos) << run.err;
}

TEST_F(ReplayCli, AMissingStoreIsAnErrorAndIsNotCreated) {
  const auto run = agvsim("replay --db " + quoted(path("none.sqlite")) + " --run 1 -o " + quoted(path("run.html")));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("none.sqlite: no such results store"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(path("none.sqlite")));
}

TEST_F(ReplayCli, AStoredLayoutPathThatIsGoneCanBeReplacedWithLayout) {
  // Simulate on a copy of the paper layout, then remove the copy.
  fs::create_directories(scratch() / "layout");
  for (const char* file : {"nodes.csv", "edges.csv", "obstacles.csv", "layout.csv"}) {
    fs::copy_file(kPaper + "/" + file, scratch() / "layout" / file);
  }
  simulate("--trace --layout " + quoted(path("layout")));
  fs::remove_all(scratch() / "layout");

  const auto gone = agvsim("replay --db " + db() + " --run 1 -o " + quoted(path("run.html")));
  EXPECT_EQ(gone.exit_code, 1);
  EXPECT_NE(gone.err.find("pass it with --layout PATH"), std::string::npos) << gone.err;

  const auto given = agvsim("replay --db " + db() + " --run 1 -o " + quoted(path("run.html")) + " --layout " +
                            quoted(kPaper));
  EXPECT_EQ(given.exit_code, 0) << given.err;
  EXPECT_TRUE(fs::exists(path("run.html")));
}

TEST_F(ReplayCli, ALayoutWithoutTheRunsNodesIsRefused) {
  simulate("--trace");
  const auto folder = scratch() / "tiny";
  fs::create_directories(folder);
  std::ofstream(folder / "nodes.csv") << "id,kind,x_m,y_m\nX,park,0,0\nY,waypoint,1,0\n";
  std::ofstream(folder / "edges.csv") << "from,to\nX,Y\n";
  const auto run = agvsim("replay --db " + db() + " --run 1 -o " + quoted(path("run.html")) + " --layout " +
                          quoted(folder.string()));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("the layout does not have"), std::string::npos) << run.err;
}

}  // namespace
