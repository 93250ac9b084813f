// `--motion paper|grid` (RunSpec::motion): the unit-time grid preset for any
// run, the physical model for a LoRR problem; recorded as the scenario
// setting `motion`, so runs under different motion never share a scenario
// key, and absent from every run that keeps its default.
#include "agvsim/io/scenario_identity.hpp"
#include "agvsim/runner/run_pipeline.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>

namespace agvsim {
namespace {

const std::string kTiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";
const std::string kLorrProblem = std::string(AGVSIM_TEST_DATA_DIR) + "/lorr/small.json";

RunSpec tiny_spec(const std::string& motion) {
  RunSpec spec;
  spec.layout = kTiny;
  spec.tasks = kTiny + "/tasks.csv";
  spec.policy = "shortest";
  spec.motion = motion;
  return spec;
}

RunSpec lorr_spec(const std::string& motion) {
  RunSpec spec;
  spec.orders = kLorrProblem;
  spec.policy = "shortest";
  spec.motion = motion;
  return spec;
}

std::optional<std::string> setting(const PreparedRun& run, const std::string& key) {
  const auto& settings = run.info.scenario_settings;
  const auto it = std::find_if(settings.begin(), settings.end(), [&](const auto& kv) { return kv.first == key; });
  if (it == settings.end()) return std::nullopt;
  return it->second;
}

bool same_motion(const MotionConfig& a, const MotionConfig& b) {
  return a.max_speed_mps == b.max_speed_mps && a.max_reverse_speed_mps == b.max_reverse_speed_mps &&
         a.max_turn_rate_radps == b.max_turn_rate_radps && a.acceleration_mps2 == b.acceleration_mps2 &&
         a.halt_duration_s == b.halt_duration_s && a.load_duration_s == b.load_duration_s &&
         a.unload_duration_s == b.unload_duration_s;
}

TEST(MotionOption, GridDrivesAnyScenarioWithTheUnitTimeGridPreset) {
  PreparedRun grid = prepare(tiny_spec("grid"));
  EXPECT_TRUE(same_motion(grid.scenario->config.motion, grid_unit_time_motion()));
  EXPECT_EQ(setting(grid, "motion"), "grid-unit-time");
  const ExecutedRun run = execute(grid, nullptr);
  EXPECT_EQ(run.result.status, RunStatus::completed);
}

TEST(MotionOption, TheDefaultAndAnExplicitPaperLeaveTheScenarioAsItWas) {
  for (const char* motion : {"", "paper"}) {
    SCOPED_TRACE(motion);
    const PreparedRun paper = prepare(tiny_spec(motion));
    EXPECT_TRUE(same_motion(paper.scenario->config.motion, MotionConfig{}));
    EXPECT_FALSE(setting(paper, "motion"));
  }
}

TEST(MotionOption, RunsUnderDifferentMotionNeverShareAScenarioKey) {
  const PreparedRun paper = prepare(tiny_spec("paper"));
  const PreparedRun grid = prepare(tiny_spec("grid"));
  const auto key = [](const PreparedRun& p) {
    return scenario_fingerprint(p.scenario->layout, p.scenario->tasks, p.info.energy_preset, p.info.scenario_settings,
                                p.info.tasks_generator);
  };
  EXPECT_NE(key(paper), key(grid));
  EXPECT_EQ(key(paper), key(prepare(tiny_spec(""))));
}

TEST(MotionOption, ALorrProblemDrivesOnTheGridUnlessPaperIsAskedFor) {
  const PreparedRun by_default = prepare(lorr_spec(""));
  EXPECT_TRUE(same_motion(by_default.scenario->config.motion, grid_unit_time_motion()));
  EXPECT_EQ(setting(by_default, "motion"), "grid-unit-time");
  const PreparedRun paper = prepare(lorr_spec("paper"));
  EXPECT_TRUE(same_motion(paper.scenario->config.motion, MotionConfig{}));
  EXPECT_FALSE(setting(paper, "motion"));
}

TEST(MotionOption, AnUnknownPresetIsRefusedNamingTheKnownOnes) {
  try {
    (void)prepare(tiny_spec("hover"));
    FAIL() << "no refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown motion preset 'hover' (known: paper, grid)"), std::string::npos)
        << e.what();
  }
}

class MotionOptionCli : public testing::CliTest {};

TEST_F(MotionOptionCli, SimulateTakesEitherPresetAndRefusesAnyOther) {
  const std::string scenario = "--layout " + testing::quoted(kTiny) + " --tasks " + testing::quoted(kTiny + "/tasks.csv");
  const auto paper = agvsim("simulate --policy shortest " + scenario + " --motion paper");
  const auto grid = agvsim("simulate --policy shortest " + scenario + " --motion grid");
  EXPECT_EQ(paper.exit_code, 0) << paper.err;
  EXPECT_EQ(grid.exit_code, 0) << grid.err;
  // No load and unload time and quarter turns per second: the same tasks take another time.
  const auto makespan_line = [](const std::string& out) {
    const auto at = out.find("makespan");
    return at == std::string::npos ? std::string() : out.substr(at, out.find('\n', at) - at);
  };
  ASSERT_FALSE(makespan_line(paper.out).empty()) << paper.out;
  EXPECT_NE(makespan_line(paper.out), makespan_line(grid.out));
  const auto unknown = agvsim("simulate --policy shortest " + scenario + " --motion hover");
  EXPECT_EQ(unknown.exit_code, 2) << unknown.out << unknown.err;
  EXPECT_NE(unknown.err.find("--motion"), std::string::npos) << unknown.err;
}

}  // namespace
}  // namespace agvsim
