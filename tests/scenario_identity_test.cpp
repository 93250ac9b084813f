// Scenario identity (scenario_identity.hpp): the fingerprint runs are grouped
// and paired by, and the views that never pool two scenarios.
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/scenario_identity.hpp"
#include "agvsim/reports/comparison_report.hpp"

#include "support/report_store.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using testing::one_task;
using testing::two_node_layout;

std::string key_of(const Layout& layout, const std::vector<Task>& tasks, const SimulationConfig& config,
                   std::size_t fleet = 1, std::string_view energy = "paper") {
  return scenario_fingerprint(layout, tasks, energy, describe_scenario_settings(config, fleet));
}

TEST(ScenarioIdentity, EqualInputsGiveEqualFingerprintsOfSixteenHexDigits) {
  const std::string key = key_of(two_node_layout(), one_task(), SimulationConfig{});
  EXPECT_EQ(key.size(), 16u);
  EXPECT_EQ(key.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(key, key_of(two_node_layout(), one_task(), SimulationConfig{}));
}

TEST(ScenarioIdentity, EveryPartOfTheScenarioChangesTheFingerprint) {
  const SimulationConfig config;
  const std::string base = key_of(two_node_layout(), one_task(), config);

  Layout other;
  other.add_node({"R1", NodeKind::rack, {0.0, 0.0}, {}});
  other.add_node({"D1", NodeKind::door, {5.0, 0.0}, {}});  // 1 m further
  other.add_aisle({0, 1, 2.0});
  EXPECT_NE(key_of(other, one_task(), config), base) << "a node moved";

  auto later = one_task();
  later[0].release_s += 1.0;
  EXPECT_NE(key_of(two_node_layout(), later, config), base) << "a release time";
  EXPECT_NE(key_of(two_node_layout(), one_task(), config, 2), base) << "the fleet";
  EXPECT_NE(key_of(two_node_layout(), one_task(), config, 1, "physical"), base) << "the energy preset";
  SimulationConfig slower = config;
  slower.motion.max_speed_mps = 0.5;
  EXPECT_NE(key_of(two_node_layout(), one_task(), slower), base) << "the motion";
  SimulationConfig shift = config;
  shift.shift_s = 3600.0;
  EXPECT_NE(key_of(two_node_layout(), one_task(), shift), base) << "the shift length";
}

TEST(ScenarioIdentity, RunLimitsAndTheSeedAreNotPartOfTheScenario) {
  const SimulationConfig config;
  SimulationConfig capped = config;
  capped.max_sim_time_s = 1200.0;  // a learner's evaluation cap
  capped.seed = 7;
  EXPECT_EQ(key_of(two_node_layout(), one_task(), capped), key_of(two_node_layout(), one_task(), config));
}

TEST(ScenarioIdentity, DefaultNamesComeFromTheLayoutAndTaskFiles) {
  EXPECT_EQ(default_scenario_name("data/paper", "data/paper/tasks.csv"), "paper/tasks");
  EXPECT_EQ(default_scenario_name("data/paper/", "/tmp/g300/orders900.csv"), "paper/orders900");
  EXPECT_EQ(default_scenario_name("maps/warehouse-10-20-10-2-1.map", ""), "warehouse-10-20-10-2-1");
}

// Two warehouses under one label: the store keeps them apart by fingerprint.
class ScenarioStore : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("agvsim_scenario_identity_" + std::to_string(::getpid()) + ".sqlite")).string();
    std::filesystem::remove(path_);
  }
  void TearDown() override {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + suffix);
  }
  std::int64_t write(ResultStore& store, const Layout& layout, const std::string& policy, double energy_j,
                     std::uint64_t seed = 1) {
    RunInfo info;
    info.policy = policy;
    info.seed = seed;
    info.layout = "l";
    info.tasks_file = "t";
    info.energy_preset = "paper";
    info.scenario = "same-label";
    info.scenario_settings = describe_scenario_settings(SimulationConfig{}, 1);
    RunResult r;
    r.total_energy_j = energy_j;
    r.energy_lower_bound_j = 1.0;
    r.tasks_completed = 1;
    r.status = RunStatus::completed;
    r.dispatcher = "fixed";
    r.agvs.resize(1);
    TaskRecord t;
    t.task = 0;
    r.tasks = {t};
    return store.write_run(info, r, layout, one_task());
  }
  std::string path_;
};

TEST_F(ScenarioStore, ViewsNeverPoolOrPairRunsOfTwoWarehousesWithOneLabel) {
  Layout far;
  far.add_node({"R1", NodeKind::rack, {0.0, 0.0}, {}});
  far.add_node({"D1", NodeKind::door, {40.0, 0.0}, {}});
  far.add_aisle({0, 1, 40.0});
  ResultStore store(path_);
  write(store, two_node_layout(), "shortest", 1000.0);
  write(store, two_node_layout(), "reserve", 1100.0);
  write(store, far, "shortest", 9000.0);
  const auto keys = store.query("SELECT DISTINCT scenario_key FROM runs");
  ASSERT_EQ(keys.size(), 2u);
  // shortest appears twice, once per warehouse, each with one run.
  EXPECT_EQ(store.query("SELECT policy, runs, energy_mean_j FROM policy_comparison WHERE policy = 'shortest' "
                        "ORDER BY energy_mean_j"),
            (std::vector<std::vector<std::string>>{{"shortest", "1", "1000"}, {"shortest", "1", "9000"}}));
  // The pair compares the runs on the near warehouse only: 1100 - 1000.
  EXPECT_EQ(store.query("SELECT policy_a, policy_b, pairs, energy_diff_mean_j FROM paired_comparison "
                        "WHERE policy_a = 'reserve'"),
            (std::vector<std::vector<std::string>>{{"reserve", "shortest", "1", "100"}}));
  // One name, two fingerprints: the views say which is which.
  EXPECT_EQ(store.query("SELECT count(DISTINCT scenario), count(DISTINCT scenario_key) FROM policy_comparison"),
            (std::vector<std::vector<std::string>>{{"1", "2"}}));
}

TEST_F(ScenarioStore, ReportFiltersByScenarioNameOrFingerprintPrefix) {
  ResultStore store(path_);
  write(store, two_node_layout(), "shortest", 1000.0);
  Layout far;
  far.add_node({"R1", NodeKind::rack, {0.0, 0.0}, {}});
  far.add_node({"D1", NodeKind::door, {40.0, 0.0}, {}});
  far.add_aisle({0, 1, 40.0});
  const std::int64_t far_run = write(store, far, "shortest", 9000.0);
  const std::string far_key = store.query("SELECT substr(scenario_key, 1, 8) FROM runs WHERE run_id = ?1",
                                          {std::to_string(far_run)}).at(0).at(0);
  ReportFilter by_key;
  by_key.scenarios = {far_key};
  const Table t = policy_comparison_table(store, by_key);
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][1], "same-label [" + far_key + "]") << "the report names the scenario with its digits";
  EXPECT_EQ(t.rows[0][6], "9.00") << "energy_kj of the far warehouse only";
  ReportFilter by_name;
  by_name.scenarios = {"same-label"};
  EXPECT_EQ(policy_comparison_table(store, by_name).rows.size(), 2u);
  ReportFilter none;
  none.scenarios = {"other"};
  EXPECT_TRUE(policy_comparison_table(store, none).rows.empty());
}

TEST_F(ScenarioStore, SeedsThatChangedNothingReadAsOneOutcomeNotAZeroInterval) {
  ResultStore store(path_);
  for (const std::uint64_t seed : {1, 2, 3}) write(store, two_node_layout(), "shortest", 1000.0, seed);
  write(store, two_node_layout(), "reserve", 1000.0, 1);
  write(store, two_node_layout(), "reserve", 1200.0, 2);
  const Table t = policy_comparison_table(store, ReportFilter{});
  ASSERT_EQ(t.rows.size(), 2u);
  const auto& reserve = t.rows[0][0] == "reserve" ? t.rows[0] : t.rows[1];
  const auto& shortest = t.rows[0][0] == "shortest" ? t.rows[0] : t.rows[1];
  EXPECT_EQ(shortest[8], "1 outcome");
  EXPECT_EQ(shortest.back(), "1");
  EXPECT_NE(reserve[8], "1 outcome");
  EXPECT_EQ(reserve.back(), "2");
}

}  // namespace
}  // namespace agvsim
