// The agvsim program as a user runs it: exit codes, messages, files written.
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

const std::string kCli = AGVSIM_CLI_PATH;
const std::string kSource = AGVSIM_SOURCE_DIR;
const std::string kPaper = kSource + "/data/paper";

struct CliRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string text(in ? static_cast<std::size_t>(in.tellg()) : 0, '\0');
  in.seekg(0);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// A scratch folder per test, removed afterwards.
class AgvsimCli : public ::testing::Test {
 protected:
  AgvsimCli() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    scratch_ = fs::temp_directory_path() /
               ("agvsim-cli-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  ~AgvsimCli() override {
    std::error_code ignored;
    fs::remove_all(scratch_, ignored);
  }

  CliRun agvsim(const std::string& arguments) const {
    const auto out = scratch_ / "stdout.txt", err = scratch_ / "stderr.txt";
    const std::string command = quoted(kCli) + " " + arguments + " >" + quoted(out.string()) +
                                " 2>" + quoted(err.string());
    const int status = std::system(command.c_str());
    CliRun run;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = read_text(out);
    run.err = read_text(err);
    return run;
  }

  const fs::path& scratch() const { return scratch_; }

 private:
  fs::path scratch_;
};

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
  const std::string test_command =
      "bash .ci/install-deps && cmake --preset dev && cmake --build --preset dev && ctest --preset dev";
  const std::string main_command =
      "bash .ci/install-deps && cmake --preset release && cmake --build --preset release && "
      "build/release/cli/agvsim layout validate data/paper --tasks data/paper/tasks.csv && "
      "build/release/cli/agvsim layout render data/paper -o paper-map.svg --tasks data/paper/tasks.csv";
  const auto readme = read_text(kSource + "/README.md");
  EXPECT_NE(readme.find(main_command + "\n" + test_command + "\n"), std::string::npos)
      << "README.md must open with the two set-up commands";
  EXPECT_LT(readme.find(main_command), readme.find("\n## "));
  const auto ci = read_text(kSource + "/.ci/run");
  EXPECT_NE(ci.find("\n" + test_command + "\n"), std::string::npos) << ci;
  EXPECT_NE(ci.find("set -euo pipefail"), std::string::npos);
}

}  // namespace
