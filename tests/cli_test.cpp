// The agvsim program as a user runs it: exit codes, messages, files written.
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kSource = AGVSIM_SOURCE_DIR;
const std::string kPaper = kSource + "/data/paper";

using agvsim::testing::quoted;
using agvsim::testing::read_text;

class AgvsimCli : public agvsim::testing::CliTest {};

TEST_F(AgvsimCli, HelpExitsZeroAndListsTheLayoutCommand) {
  const auto run = agvsim("--help");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("layout"), std::string::npos) << run.out;
}

TEST_F(AgvsimCli, VersionPrintsProgramNameAndVersion) {
  const auto run = agvsim("--version");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_TRUE(std::regex_match(run.out, std::regex("agvsim [0-9]+\\.[0-9]+\\.[0-9]+\n"))) << run.out;
}

TEST_F(AgvsimCli, ValidateSummarisesThePaperWarehouseAndExitsZero) {
  const auto run = agvsim("layout validate " + quoted(kPaper) + " --tasks " + quoted(kPaper + "/tasks.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("outline: 82 x 66 m"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("racks: 39"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("halt 42"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("park 30"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("aisles: "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("1 strongly connected component"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("all 520 nodes reachable from the 30 parks"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("tasks: 30 checked"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\nvalid\n"), std::string::npos) << run.out;
  EXPECT_TRUE(run.err.empty()) << run.err;
}

TEST_F(AgvsimCli, ValidateRejectsADuplicateNodeIdWithItsLine) {
  const auto folder = scratch() / "bad";
  fs::create_directories(folder);
  std::ofstream(folder / "nodes.csv") << "id,kind,x_m,y_m\nA,waypoint,0,0\nA,waypoint,1,0\n";
  std::ofstream(folder / "edges.csv") << "from,to\n";
  const auto run = agvsim("layout validate " + quoted(folder.string()));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("nodes.csv:3:"), std::string::npos) << run.err;
}

TEST_F(AgvsimCli, ValidateRejectsTasksNamingUnknownNodes) {
  const auto tasks = scratch() / "tasks.csv";
  std::ofstream(tasks) << "id,type,load,unload\n1,delivered,Door,NOPE99\n";
  const auto run = agvsim("layout validate " + quoted(kPaper) + " --tasks " + quoted(tasks.string()));
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("tasks.csv:2:"), std::string::npos) << run.err;
}

TEST_F(AgvsimCli, ValidateOfAMissingPathFailsWithAMessage) {
  const auto missing = (scratch() / "no-such-layout").string();
  const auto run = agvsim("layout validate " + quoted(missing));
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("no-such-layout"), std::string::npos) << run.err;
}

TEST_F(AgvsimCli, UsageErrorsExitTwo) {
  EXPECT_EQ(agvsim("layout validate").exit_code, 2);
  EXPECT_EQ(agvsim("layout").exit_code, 2);
  EXPECT_EQ(agvsim("no-such-command").exit_code, 2);
  EXPECT_EQ(agvsim("layout render " + quoted(kPaper)).exit_code, 2);  // -o is required
}

TEST_F(AgvsimCli, RenderWritesAnSvgMapAndNoTemporaryFile) {
  const auto map = scratch() / "map.svg";
  const auto run = agvsim("layout render " + quoted(kPaper) + " -o " + quoted(map.string()) +
                          " --tasks " + quoted(kPaper + "/tasks.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto svg = read_text(map);
  EXPECT_TRUE(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0) << svg.substr(0, 80);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find(">A24<"), std::string::npos);
  for (const auto& entry : fs::directory_iterator(scratch())) {
    EXPECT_NE(entry.path().extension(), ".partial") << "left behind: " << entry.path();
  }
}

TEST_F(AgvsimCli, RenderFailureKeepsTheOldFile) {
  const auto map = scratch() / "map.svg";
  std::ofstream(map) << "old map";
  const auto tasks = scratch() / "tasks.csv";
  std::ofstream(tasks) << "id,type,load,unload\n1,delivered,Door,NOPE99\n";
  const auto run = agvsim("layout render " + quoted(kPaper) + " -o " + quoted(map.string()) +
                          " --tasks " + quoted(tasks.string()));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(read_text(map), "old map");
}

TEST_F(AgvsimCli, RenderIntoAMissingFolderFailsWithAMessage) {
  const auto map = scratch() / "no-such-folder" / "map.svg";
  const auto run = agvsim("layout render " + quoted(kPaper) + " -o " + quoted(map.string()));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("no-such-folder"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(map));
}

TEST(ReadmeAndCi, CiRunsTheReadmeTestCommandVerbatim) {
  // The README opens with a code block of exactly two set-up commands: the
  // main job, then the test command that .ci/run must run as written.
  const auto readme = read_text(kSource + "/README.md");
  const auto block = readme.find("```\n");
  ASSERT_NE(block, std::string::npos);
  EXPECT_LT(block, readme.find("\n## ")) << "the set-up commands come before any section";
  const auto first = block + 4;
  const auto second = readme.find('\n', first) + 1;
  const auto close = readme.find('\n', second) + 1;
  const std::string main_command = readme.substr(first, second - first - 1);
  const std::string test_command = readme.substr(second, close - second - 1);
  EXPECT_EQ(readme.substr(close, 4), "```\n") << "exactly two commands";
  EXPECT_EQ(main_command.rfind("bash .ci/install-deps && ", 0), 0u) << main_command;
  EXPECT_NE(main_command.find("build/release/cli/agvsim "), std::string::npos) << main_command;
  EXPECT_EQ(test_command.rfind("bash .ci/install-deps && ", 0), 0u) << test_command;
  EXPECT_NE(test_command.find("ctest"), std::string::npos) << test_command;
  const auto ci = read_text(kSource + "/.ci/run");
  EXPECT_NE(ci.find("\n" + test_command + "\n"), std::string::npos) << ci;
  EXPECT_NE(ci.find("set -euo pipefail"), std::string::npos);
}

}  // namespace
