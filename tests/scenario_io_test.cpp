// Conflict-scenario folders (scenario_io.hpp): expect.csv, settings.csv and
// README.md read on top of the layout and task readers, every problem of
// every file reported as file:line.
#include "agvsim/io/scenario_io.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::vector<std::string> kPolicies{"shortest", "dstar-lite", "reserve"};

// One AGV in a park spur off a two-rack aisle.
class ScenarioFolderTest : public ::testing::Test {
 protected:
  ScenarioFolderTest() {
    dir_.write("s/nodes.csv", "id,kind,x_m,y_m\nP1,park,0,0\nA,rack,0,1.5\nB,rack,1.5,1.5\n");
    dir_.write("s/edges.csv", "from,to\nP1,A\nA,B\n");
    dir_.write("s/tasks.csv", "id,type,load,unload\nt1,relocated,A,B\n");
    dir_.write("s/expect.csv", "policy,tasks_done,status,max_conflicts,max_deadlocks,checker\n"
                               "shortest,all,completed,0,0,pass\n");
  }
  std::string folder() const { return dir_.path("s"); }
  std::string at(const std::string& file, std::size_t line) const {
    return dir_.path("s/" + file) + ":" + std::to_string(line) + ": ";
  }
  std::vector<std::string> problems() const {
    return diagnostics_of([&] { load_conflict_scenario(folder(), kPolicies); });
  }
  void write(const std::string& file, const std::string& text) const { dir_.write("s/" + file, text); }

  test::ScratchFolder dir_;
};

TEST_F(ScenarioFolderTest, ReadsLayoutTasksExpectationsSettingsAndDescription) {
  write("expect.csv", "status,policy,tasks_done,checker\ncompleted,shortest,all,pass\n"
                      "unresolvable_deadlock,reserve,0,any\n");
  write("settings.csv", "option,value\nagvs,1\nbattery_kwh,0.5\nidle,nearest-park\nlow_soc,0\nmax_sim_time,600\n");
  write("README.md", "\n# One AGV moves goods next door.\n\nMore text.\n");
  const ConflictScenario s = load_conflict_scenario(folder(), kPolicies);
  EXPECT_EQ(s.name, "s");
  EXPECT_EQ(s.description, "One AGV moves goods next door.");
  EXPECT_EQ(s.layout.node_count(), 3u);
  ASSERT_EQ(s.tasks.size(), 1u);
  ASSERT_EQ(s.expectations.size(), 2u);
  const ScenarioExpectation& first = s.expectations[0];
  EXPECT_EQ(first.policy, "shortest");
  EXPECT_FALSE(first.tasks_done.has_value()) << "'all' is every task";
  EXPECT_EQ(first.status, RunStatus::completed);
  EXPECT_FALSE(first.max_conflicts.has_value()) << "no column: no cap";
  EXPECT_TRUE(first.checker_must_pass);
  EXPECT_EQ(first.line, 2u);
  const ScenarioExpectation& second = s.expectations[1];
  EXPECT_EQ(second.tasks_done, std::optional<std::size_t>(0));
  EXPECT_EQ(second.status, RunStatus::unresolvable_deadlock);
  EXPECT_FALSE(second.checker_must_pass);
  EXPECT_EQ(s.settings.agvs, std::optional<std::size_t>(1));
  EXPECT_EQ(s.settings.battery_kwh, std::optional<double>(0.5));
  EXPECT_EQ(s.settings.idle, std::optional<IdleRule>(IdleRule::nearest_park));
  EXPECT_EQ(s.settings.low_soc, std::optional<double>(0.0));
  EXPECT_EQ(s.settings.max_sim_time_s, std::optional<double>(600.0));
  EXPECT_FALSE(s.settings.dispatch.has_value());
}

TEST_F(ScenarioFolderTest, EmptyCapsMeanNoCapAndWithoutReadmeThereIsNoDescription) {
  write("expect.csv", "policy,tasks_done,status,max_conflicts,max_deadlocks,checker\nshortest,1,completed,,,\n");
  const ConflictScenario s = load_conflict_scenario(folder(), kPolicies);
  ASSERT_EQ(s.expectations.size(), 1u);
  EXPECT_FALSE(s.expectations[0].max_conflicts.has_value());
  EXPECT_FALSE(s.expectations[0].max_deadlocks.has_value());
  EXPECT_TRUE(s.expectations[0].checker_must_pass) << "an empty checker field means pass";
  EXPECT_EQ(s.description, "");
}

TEST_F(ScenarioFolderTest, BadExpectRowsAreReportedWithTheirLines) {
  write("expect.csv", "policy,tasks_done,status,max_conflicts,max_deadlocks,checker\n"
                      "shortest,all,finished,0,0,pass\n"
                      "dstar-lite,some,completed,0,0,pass\n"
                      "reserve,all,completed,-1,1.5,maybe\n"
                      "shortest,all,completed,0,0,pass\n"
                      ",all,completed\n");
  const auto lines = problems();
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 2), "unknown status 'finished' (expected completed, "));
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 2), "gridlock"));
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 3), "tasks_done 'some' is not a whole number"));
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 4), "max_conflicts must not be negative, got -1"));
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 4), "max_deadlocks '1.5' is not a whole number"));
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 4), "checker 'maybe' is neither 'pass' nor 'any'"));
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 5), "policy 'shortest' is listed twice (first on line 2)"));
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 6), "missing value for 'policy'"));
}

TEST_F(ScenarioFolderTest, AnUnknownPolicyIsRefusedNamingTheKnownOnes) {
  write("expect.csv", "policy,tasks_done,status\nshortest,all,completed\nastar,all,completed\n");
  EXPECT_TRUE(has_diagnostic(problems(), at("expect.csv", 3),
                             "unknown policy 'astar' (expected shortest, dstar-lite, reserve)"));
  // Without a list of policies the name is not checked.
  EXPECT_EQ(load_conflict_scenario(folder()).expectations.size(), 2u);
}

TEST_F(ScenarioFolderTest, MoreTasksDoneThanTasksIsRefused) {
  write("expect.csv", "policy,tasks_done,status\nshortest,2,completed\n");
  EXPECT_TRUE(has_diagnostic(problems(), at("expect.csv", 2), "tasks_done 2 is more than the 1 tasks in tasks.csv"));
}

TEST_F(ScenarioFolderTest, HeaderProblemsAndAnEmptyExpectFile) {
  write("expect.csv", "policy,tasks_done\nshortest,all\n");
  EXPECT_TRUE(has_diagnostic(problems(), at("expect.csv", 1), "missing required column 'status'"));
  write("expect.csv", "policy,tasks_done,status,note\n");
  EXPECT_TRUE(has_diagnostic(problems(), at("expect.csv", 1), "unknown column 'note'"));
  write("expect.csv", "policy,tasks_done,status\n");
  EXPECT_TRUE(has_diagnostic(problems(), at("expect.csv", 1), "no expectations: give one row per policy"));
}

TEST_F(ScenarioFolderTest, MissingFilesAreNamed) {
  std::filesystem::remove(dir_.path("s/expect.csv"));
  std::filesystem::remove(dir_.path("s/tasks.csv"));
  auto lines = problems();
  EXPECT_TRUE(has_diagnostic(lines, dir_.path("s/expect.csv") + ": ", "no such file"));
  EXPECT_TRUE(has_diagnostic(lines, dir_.path("s/tasks.csv") + ": ", "no such file"));
  std::filesystem::remove(dir_.path("s/nodes.csv"));
  lines = problems();
  EXPECT_TRUE(has_diagnostic(lines, dir_.path("s/nodes.csv"), "no such file"));
  EXPECT_TRUE(has_diagnostic(lines, dir_.path("s/tasks.csv") + ": ", "no such file"));
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { load_conflict_scenario(dir_.path("nowhere")); }),
                             dir_.path("nowhere") + ": ", "no such scenario folder"));
}

TEST_F(ScenarioFolderTest, ProblemsOfTasksAndExpectationsComeTogether) {
  write("tasks.csv", "id,type,load,unload\nt1,relocated,A,Z\n");
  write("expect.csv", "policy,tasks_done,status\nshortest,all,done\n");
  const auto lines = problems();
  EXPECT_TRUE(has_diagnostic(lines, at("tasks.csv", 2), "unload 'Z' is not a node id or alias"));
  EXPECT_TRUE(has_diagnostic(lines, at("expect.csv", 2), "unknown status 'done'"));
}

TEST_F(ScenarioFolderTest, SettingsRefuseUnknownOptionsAndBadValues) {
  write("settings.csv", "option,value\n"
                        "mtbf_h,2\n"
                        "agvs,0\n"
                        "low_soc,1.5\n"
                        "battery_kwh,0\n"
                        "dispatch,random\n"
                        "agvs,2\n"
                        "idle,wander\n"
                        "seed,-1\n"
                        "energy,solar\n"
                        "initial_soc,\n");
  const auto lines = problems();
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 2), "unknown option 'mtbf_h' (a scenario may set agvs, "));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 3), "agvs must be a whole number >= 1, got '0'"));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 4), "low_soc must be at most 1, got 1.5"));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 5), "battery_kwh must be above 0, got 0"));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 6), "unknown dispatcher 'random' (expected "));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 7), "option 'agvs' is set twice (first on line 3)"));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 8), "unknown idle rule 'wander'"));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 9), "seed must be a whole number >= 0, got '-1'"));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 10), "unknown energy model 'solar'"));
  EXPECT_TRUE(has_diagnostic(lines, at("settings.csv", 11), "missing value for 'value'"));
}

TEST_F(ScenarioFolderTest, LowSocMustStayBelowTargetSoc) {
  write("settings.csv", "option,value\nlow_soc,0.96\n");
  EXPECT_TRUE(has_diagnostic(problems(), at("settings.csv", 2), "low_soc 0.96 must be below target_soc 0.95"));
  write("settings.csv", "option,value\nlow_soc,0.5\ntarget_soc,0.4\n");
  EXPECT_TRUE(has_diagnostic(problems(), at("settings.csv", 2), "low_soc 0.5 must be below target_soc 0.4"));
}

TEST(FindConflictScenarios, ListsTheSubfoldersHoldingAnExpectFileSorted) {
  test::ScratchFolder dir;
  dir.write("b/expect.csv", "");
  dir.write("a/expect.csv", "");
  dir.write("notes/README.md", "not a scenario\n");
  EXPECT_EQ(find_conflict_scenarios(dir.path()),
            (std::vector<std::string>{dir.path("a"), dir.path("b")}));
  EXPECT_EQ(find_conflict_scenarios(dir.path("a")), std::vector<std::string>{dir.path("a")})
      << "a scenario folder itself is a set of one";
}

TEST(FindConflictScenarios, RefusesAFolderWithoutScenariosAndAMissingFolder) {
  test::ScratchFolder dir;
  dir.write("notes/README.md", "not a scenario\n");
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { find_conflict_scenarios(dir.path()); }), dir.path() + ": ",
                             "no scenario folders"));
  EXPECT_TRUE(has_diagnostic(diagnostics_of([&] { find_conflict_scenarios(dir.path("gone")); }),
                             dir.path("gone") + ": ", "no such folder"));
}

TEST(ScenarioSettingNames, NameEveryOptionSettingsCsvAccepts) {
  const auto names = scenario_setting_names();
  for (const char* name : {"agvs", "dispatch", "idle", "battery_kwh", "initial_soc", "low_soc", "target_soc",
                           "charge_kw", "energy", "seed", "max_sim_time"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
}

}  // namespace
}  // namespace agvsim
