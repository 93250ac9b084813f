// League of Robot Runners problems: the reader (problem -> layout, fleet,
// tasks), each refusal at its file:line or JSON pointer, and a small instance
// run as a shift through the pipeline with every classical policy.
#include "agvsim/core/motion.hpp"
#include "agvsim/io/lorr_io.hpp"
#include "agvsim/runner/run_pipeline.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

namespace agvsim {
namespace {

using test::diagnostics_of;
using test::has_diagnostic;

const std::string kLorr = std::string(AGVSIM_TEST_DATA_DIR) + "/lorr";
const std::string kSmall = kLorr + "/small.json";

TEST(LorrProblem, ReadsTheMapTheAgentsAndTheTasks) {
  const LorrProblem problem = load_lorr_problem(kSmall);
  EXPECT_EQ(problem.map_file, kLorr + "/small.map");
  EXPECT_EQ(problem.team_size, 3u);
  EXPECT_DOUBLE_EQ(problem.tasks_reveal, 1.5);
  EXPECT_EQ(problem.agent_counter, 3u);
  EXPECT_EQ(problem.layout.outline().width_m, 8.0);
  EXPECT_EQ(problem.layout.outline().height_m, 5.0);
  EXPECT_EQ(problem.layout.node_count(), 40u - 8u);  // 'E' and 'S' are passable
  ASSERT_EQ(problem.starts.size(), 3u);
  // Linearised locations: row * width + column.
  EXPECT_EQ(problem.layout.node(problem.starts[0]).id, "r0c0");
  EXPECT_EQ(problem.layout.node(problem.starts[1]).id, "r0c7");
  EXPECT_EQ(problem.layout.node(problem.starts[2]).id, "r4c7");
  ASSERT_EQ(problem.tasks.size(), 5u);
  EXPECT_EQ(problem.tasks[0].id, "0");
  EXPECT_EQ(problem.tasks[0].load_name, "r2c0");
  EXPECT_EQ(problem.tasks[0].unload_name, "r2c7");
  // Three errands: first to last, the middle one dropped and counted.
  EXPECT_EQ(problem.tasks[1].load_name, "r4c0");
  EXPECT_EQ(problem.tasks[1].unload_name, "r2c3");
  EXPECT_EQ(problem.dropped_errands, 1u);
  EXPECT_EQ(problem.task_lines, (std::vector<std::size_t>{3, 4, 5, 6, 7}));
  for (const Task& t : problem.tasks) EXPECT_EQ(t.release_s, 0.0);
}

TEST(LorrProblem, AFewerAgentsOptionTakesTheFirstAgents) {
  const LorrProblem problem = load_lorr_problem(kSmall, 2);
  EXPECT_EQ(problem.team_size, 2u);
  EXPECT_EQ(problem.starts.size(), 2u);
  EXPECT_TRUE(has_diagnostic(diagnostics_of([] { load_lorr_problem(kSmall, 4); }), kSmall + ": ",
                             "/teamSize: the problem has a team of 3, fewer than the 4 AGVs asked for"));
}

TEST(LorrProblem, PathsEndingInJsonButNotLifJsonAreProblems) {
  EXPECT_TRUE(is_lorr_problem_path("a/warehouse.json"));
  EXPECT_FALSE(is_lorr_problem_path("a/warehouse.lif.json"));
  EXPECT_FALSE(is_lorr_problem_path("a/tasks.csv"));
}

TEST(LorrProblem, GridMotionIsOneCellAndNinetyDegreesPerTimeUnit) {
  const MotionConfig motion = grid_unit_time_motion();
  EXPECT_DOUBLE_EQ(drive_duration_s(motion, 1.0, motion.max_speed_mps), 1.0);
  EXPECT_DOUBLE_EQ(turn_duration_s(motion, kGridTurnRadPerTimeUnit), 1.0);
  EXPECT_DOUBLE_EQ(drive_duration_s(motion, 1.0, motion.max_reverse_speed_mps), 3.0);
  EXPECT_EQ(motion.load_duration_s, 0.0);
}

// Refusals: each problem in its own scratch copy of the small instance.
class LorrProblemErrors : public ::testing::Test {
 protected:
  LorrProblemErrors() {
    for (const char* name : {"small.map", "small.agents", "small.tasks"}) {
      std::ifstream in(kLorr + "/" + name, std::ios::binary);
      dir_.write(name, std::string(std::istreambuf_iterator<char>(in), {}));
    }
  }
  std::vector<std::string> problems(const std::string& json) {
    const std::string path = dir_.write("p.json", json);
    return diagnostics_of([&] { load_lorr_problem(path); });
  }
  std::vector<std::string> with_file(const std::string& name, const std::string& text) {
    dir_.write(name, text);
    return problems(kGoodJson);
  }
  std::string at(const std::string& file, std::size_t line) const {
    return dir_.path(file) + ":" + std::to_string(line) + ": ";
  }
  std::string problem() const { return dir_.path("p.json") + ": "; }

  static constexpr const char* kGoodJson =
      R"({"mapFile": "small.map", "agentFile": "small.agents", "taskFile": "small.tasks",
          "teamSize": 3, "numTasksReveal": 1.5})";
  test::ScratchFolder dir_;
};

TEST_F(LorrProblemErrors, TheScratchCopyIsValid) { EXPECT_TRUE(problems(kGoodJson).empty()); }

TEST_F(LorrProblemErrors, RefusesBadJsonAtItsLine) {
  EXPECT_TRUE(has_diagnostic(problems("{\n \"teamSize\": 3,\n oops\n}"), dir_.path("p.json") + ":3: ",
                             "not valid JSON"));
  EXPECT_TRUE(has_diagnostic(problems("[1, 2]"), problem(), "the problem is not a JSON object"));
}

TEST_F(LorrProblemErrors, RefusesMissingAndMistypedMembersAtTheirPointers) {
  const auto lines = problems(R"({"mapFile": 3, "taskFile": "small.tasks", "teamSize": 0,
                                  "numTasksReveal": 0.5, "agentCounter": "x"})");
  EXPECT_TRUE(has_diagnostic(lines, problem(), "/mapFile: expected a file path, got 3"));
  EXPECT_TRUE(has_diagnostic(lines, problem(), "/agentFile: missing"));
  EXPECT_TRUE(has_diagnostic(lines, problem(), "/teamSize: expected a whole number >= 1, got 0"));
  EXPECT_TRUE(has_diagnostic(lines, problem(), "/numTasksReveal: expected a number >= 1, got 0.5"));
  EXPECT_TRUE(has_diagnostic(lines, problem(), "/agentCounter: expected a whole number >= 1, got \"x\""));
  EXPECT_TRUE(has_diagnostic(problems(R"({"mapFile": "small.map", "agentFile": "small.agents",
      "taskFile": "small.tasks"})"), problem(), "/teamSize: missing"));
  EXPECT_TRUE(has_diagnostic(problems(R"({"mapFile": "small.map", "agentFile": "small.agents",
      "taskFile": "small.tasks", "teamSize": 3})"), problem(), "/numTasksReveal: missing"));
}

TEST_F(LorrProblemErrors, RefusesAMissingFile) {
  dir_.write("p.json", R"({"mapFile": "none.map", "agentFile": "small.agents", "taskFile": "small.tasks",
                           "teamSize": 3, "numTasksReveal": 1})");
  EXPECT_FALSE(diagnostics_of([&] { load_lorr_problem(dir_.path("p.json")); }).empty());
}

TEST_F(LorrProblemErrors, RefusesAnUnknownMapCharacterAtItsRow) {
  EXPECT_TRUE(has_diagnostic(with_file("small.map", "type octile\nheight 1\nwidth 3\nmap\n.X.\n"),
                             at("small.map", 5), "unknown map character 'X'"));
}

TEST_F(LorrProblemErrors, RefusesBadAgentFiles) {
  EXPECT_TRUE(has_diagnostic(with_file("small.agents", "# only a comment\n"), dir_.path("small.agents") + ": ",
                             "empty file: expected the number of agents"));
  EXPECT_TRUE(has_diagnostic(with_file("small.agents", "three\n0\n"), at("small.agents", 1),
                             "expected the number of agents, got 'three'"));
  EXPECT_TRUE(has_diagnostic(with_file("small.agents", "2\n0\n7\n"), at("small.agents", 1),
                             "2 agents, fewer than the team of 3"));
  EXPECT_TRUE(has_diagnostic(with_file("small.agents", "4\n0\n7\n"), at("small.agents", 3),
                             "the file declares 4 agents but has 2"));
  const auto lines = with_file("small.agents", "3\n9\n40\n9\n");
  EXPECT_TRUE(has_diagnostic(lines, at("small.agents", 2), "agent 0: location 9 (row 1, column 1) is blocked"));
  EXPECT_TRUE(has_diagnostic(lines, at("small.agents", 3), "agent 1: location 40 is outside the map of 5 rows and 8 columns"));
  EXPECT_TRUE(has_diagnostic(with_file("small.agents", "3\n0\n-1\n0\n"), at("small.agents", 3),
                             "agent 1: location '-1' is not a whole number >= 0"));
  EXPECT_TRUE(has_diagnostic(with_file("small.agents", "3\n0\n7\n0\n"), at("small.agents", 4),
                             "agent 2 starts at r0c0, where another agent starts (line 2)"));
}

TEST_F(LorrProblemErrors, RefusesBadTaskFiles) {
  EXPECT_TRUE(has_diagnostic(with_file("small.tasks", "2\n16,23\n"), at("small.tasks", 2),
                             "the file declares 2 tasks but has 1"));
  const auto lines = with_file("small.tasks", "3\n16,9\n16,x\n,\n");
  EXPECT_TRUE(has_diagnostic(lines, at("small.tasks", 2), "task 0: location 9 (row 1, column 1) is blocked"));
  EXPECT_TRUE(has_diagnostic(lines, at("small.tasks", 3), "task 1: location 'x' is not a whole number"));
  EXPECT_TRUE(has_diagnostic(lines, at("small.tasks", 4), "task 2 has no location"));
}

TEST_F(LorrProblemErrors, RefusesErrandsThatCannotReachEachOther) {
  // Row 1 column 0 is walled in on this map.
  dir_.write("small.map", "type octile\nheight 3\nwidth 3\nmap\n.@.\n@..\n...\n");
  dir_.write("small.agents", "3\n2\n5\n8\n");
  EXPECT_TRUE(has_diagnostic(with_file("small.tasks", "1\n0,8\n"), at("small.tasks", 2),
                             "task 0: its errands cannot be reached one from the other"));
}

// The pipeline runs the instance as a shift: the team at its agent cells,
// grid motion, every task released at 0 and served first come first served.
TEST(LorrRun, ASmallInstanceRunsAsAShiftWithEveryClassicalPolicy) {
  for (const char* policy : {"shortest", "dstar-lite", "reserve"}) {
    SCOPED_TRACE(policy);
    RunSpec spec;
    spec.orders = kSmall;
    spec.policy = policy;
    spec.max_sim_time_s = 300.0;
    PreparedRun prepared = prepare(spec);
    EXPECT_EQ(prepared.scenario->agents, 3u);
    EXPECT_EQ(prepared.scenario->config.shift_s, 300.0);
    EXPECT_EQ(prepared.scenario->config.motion.max_turn_rate_radps, kGridTurnRadPerTimeUnit);
    EXPECT_EQ(prepared.info.layout, kLorr + "/small.map");
    const ExecutedRun run = execute(prepared, nullptr);
    EXPECT_TRUE(run.violations.empty());
    EXPECT_EQ(run.result.tasks_completed, 5u);
    EXPECT_TRUE(finished(run));
    ASSERT_EQ(run.result.agvs.size(), 3u);
    EXPECT_EQ(prepared.scenario->layout.node(run.result.agvs[2].home_node).id, "r4c7");
  }
}

}  // namespace
}  // namespace agvsim
