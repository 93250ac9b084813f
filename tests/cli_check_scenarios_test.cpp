// `agvsim check-scenarios` as a user runs it, on tiny scenario folders
// written to a scratch folder: the table, the FAIL reasons, the filters and
// the exit codes.
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using agvsim::testing::quoted;

class CheckScenariosCli : public agvsim::testing::CliTest {
 protected:
  // One AGV moves goods to the next rack: nothing can go wrong for any planner.
  std::string scenario(const std::string& name, const std::string& expect) const {
    const fs::path dir = scratch() / "set" / name;
    fs::create_directories(dir);
    std::ofstream(dir / "nodes.csv") << "id,kind,x_m,y_m\nP1,park,0,0\nA,rack,0,1.5\nB,rack,1.5,1.5\n";
    std::ofstream(dir / "edges.csv") << "from,to\nP1,A\nA,B\n";
    std::ofstream(dir / "tasks.csv") << "id,type,load,unload\nt1,relocated,A,B\n";
    std::ofstream(dir / "README.md") << "# One AGV moves goods next door.\n";
    std::ofstream(dir / "expect.csv") << "policy,tasks_done,status,max_conflicts,max_deadlocks,checker\n" << expect;
    return dir.string();
  }
  std::string set() const { return quoted((scratch() / "set").string()); }
};

TEST_F(CheckScenariosCli, AScenarioThatMeetsItsExpectationsPasses) {
  scenario("next_door", "shortest,all,completed,0,0,pass\nreserve,1,completed,,,any\n");
  const auto run = agvsim("check-scenarios " + set());
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("scenario"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("next_door"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("shortest"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("reserve"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("1/1"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("completed"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("PASS"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("FAIL"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("2 of 2 checks passed, 0 failed (1 scenario)"), std::string::npos) << run.out;
}

TEST_F(CheckScenariosCli, AWrongExpectationFailsWithItsReasonAndTheCommandToRerunIt) {
  scenario("next_door", "shortest,all,sim_time_limit,0,0,pass\n");
  const auto run = agvsim("check-scenarios " + set());
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("FAIL: status completed, expected sim_time_limit"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("rerun: agvsim simulate --layout "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("--policy shortest --max-sim-time 3600"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("0 of 1 checks passed, 1 failed"), std::string::npos) << run.out;
}

TEST_F(CheckScenariosCli, ScenarioAndPolicyFiltersPickTheRows) {
  scenario("alpha", "shortest,all,completed,0,0,pass\nreserve,all,completed,0,0,pass\n");
  scenario("beta", "shortest,all,sim_time_limit,0,0,pass\n");
  auto run = agvsim("check-scenarios " + set() + " --scenario alpha --policy reserve");
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("alpha"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("beta"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("shortest"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("1 of 1 checks passed"), std::string::npos) << run.out;

  run = agvsim("check-scenarios " + set());
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("2 of 3 checks passed, 1 failed (2 scenarios)"), std::string::npos) << run.out;

  // One scenario folder given directly is a set of one.
  run = agvsim("check-scenarios " + quoted((scratch() / "set" / "alpha").string()));
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;

  run = agvsim("check-scenarios " + set() + " --scenario gamma");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("no scenario 'gamma'"), std::string::npos) << run.err;
}

TEST_F(CheckScenariosCli, ListPrintsEachScenarioWithItsDescriptionAndRunsNothing) {
  scenario("next_door", "shortest,all,sim_time_limit,0,0,pass\n");
  const auto run = agvsim("check-scenarios " + set() + " --list");
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("next_door"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("One AGV moves goods next door."), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("FAIL"), std::string::npos) << run.out;
}

TEST_F(CheckScenariosCli, BadScenarioFilesAreReportedAsFileLineAndFail) {
  scenario("good", "shortest,all,completed,0,0,pass\n");
  const std::string bad = scenario("bad", "shortest,all,finished,0,0,pass\n");
  const auto run = agvsim("check-scenarios " + set());
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find(bad + "/expect.csv:2: unknown status 'finished'"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("bad input"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("FAIL: 1 problem in the scenario's files"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("1 of 2 checks passed"), std::string::npos) << run.out << "the good one still ran";
}

TEST_F(CheckScenariosCli, AScenarioThatCannotStartFailsWithTheReason) {
  // settings.csv asks for two AGVs; the layout has one park spot.
  const std::string dir = scenario("crowded", "shortest,all,completed,0,0,pass\n");
  std::ofstream(fs::path(dir) / "settings.csv") << "option,value\nagvs,2\n";
  const auto run = agvsim("check-scenarios " + set());
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("not run"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("FAIL: cannot start: "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("--agvs 2"), std::string::npos) << run.out << "the rerun line carries the settings";
}

TEST_F(CheckScenariosCli, UsageErrorsAndHelp) {
  scenario("next_door", "shortest,all,completed,0,0,pass\n");
  EXPECT_EQ(agvsim("check-scenarios").exit_code, 2);
  EXPECT_EQ(agvsim("check-scenarios " + set() + " --policy astar").exit_code, 2);
  const auto help = agvsim("check-scenarios --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--scenario"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("expect.csv"), std::string::npos) << help.out;
  const auto missing = agvsim("check-scenarios " + quoted((scratch() / "nowhere").string()));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("no such folder"), std::string::npos) << missing.err;
}

TEST_F(CheckScenariosCli, TheShippedScenariosAreListedWithDescriptions) {
  const auto run = agvsim("check-scenarios " + quoted(std::string(AGVSIM_SOURCE_DIR) + "/data/scenarios") + " --list");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  std::size_t lines = 0;
  for (char c : run.out) lines += c == '\n' ? 1 : 0;
  EXPECT_GE(lines, 12u) << run.out;
  for (const char* name : {"head_on_passing_bay", "dead_end_door_loop", "four_way_crossing", "twin_narrow_aisles",
                           "block_cycle_of_4", "cul_de_sac_following", "swap_through_halt_bay", "charger_on_spur",
                           "flat_agv_in_aisle"}) {
    EXPECT_NE(run.out.find(name), std::string::npos) << name << "\n" << run.out;
  }
}

}  // namespace
