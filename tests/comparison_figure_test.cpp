// The comparison charts of `agvsim report --out` (comparison_figure.hpp):
// one file per scenario, energy per task (per order for a shift) with the
// view's 95% intervals as error bars, and no bar where there is no interval
// (one run, one outcome), said in the label.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "agvsim/core/student_t.hpp"
#include "agvsim/io/process_owner.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/comparison_figure.hpp"
#include "support/report_store.hpp"
#include "support/shift_hand_run.hpp"
#include "support/xml_check.hpp"

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using test::group;
using test::parse_xml;
using testing::hand_run;
using testing::write_hand_run;
using testing::write_shift_hand_run;

class ComparisonFigureTest : public ::testing::Test {
 protected:
  ComparisonFigureTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_comparison_figure_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    store_.emplace((dir_ / "results.db").string());
  }
  ~ComparisonFigureTest() override {
    store_.reset();
    fs::remove_all(dir_);
  }
  ResultStore& store() { return *store_; }
  std::string key8(const std::string& scenario) {
    return store()
        .query("SELECT substr(scenario_key, 1, 8) FROM runs WHERE scenario = ? LIMIT 1", {scenario})
        .at(0)
        .at(0);
  }

  fs::path dir_;
  std::optional<ResultStore> store_;
};

double number_attribute(const test::XmlElement& e, const std::string& key) { return std::stod(e.attribute(key)); }

bool contains(const std::vector<std::string>& texts, const std::string& wanted) {
  return std::find(texts.begin(), texts.end(), wanted) != texts.end();
}

TEST_F(ComparisonFigureTest, OneChartPerScenarioWithErrorBarsOnlyWhereThereIsAnInterval) {
  // Scenario "paper", two tasks per run: A 10, 12, 14 kJ (5, 6, 7 kJ per task: sd 1);
  // B the same 8 kJ twice (one outcome); C once.
  for (const auto& [seed, energy] : {std::pair{1U, 10000.0}, std::pair{2U, 12000.0}, std::pair{3U, 14000.0}}) {
    write_hand_run(store(), hand_run("A", seed, energy, 2));
  }
  write_hand_run(store(), hand_run("B", 1, 8000.0, 2));
  write_hand_run(store(), hand_run("B", 2, 8000.0, 2));
  write_hand_run(store(), hand_run("C", 1, 9000.0, 2));
  // Scenario "shift": energy per order 1 and 1.5 kJ.
  write_shift_hand_run(store(), {.seed = 1, .energy_j = 2000.0, .lead_s = {100.0, 200.0}});
  write_shift_hand_run(store(), {.seed = 2, .energy_j = 3000.0, .lead_s = {100.0, 200.0}});

  const auto figures = comparison_figures(store(), ReportFilter{});
  ASSERT_EQ(figures.size(), 2U);
  EXPECT_EQ(figures[0].first, "comparison_paper_" + key8("paper") + ".svg");
  EXPECT_EQ(figures[1].first, "comparison_shift_" + key8("shift") + ".svg");

  const auto paper = parse_xml(figures[0].second);
  ASSERT_TRUE(paper.ok()) << paper.problem;
  const auto texts = paper.root->texts();
  EXPECT_TRUE(contains(texts, "A"));
  EXPECT_TRUE(contains(texts, "B (1 outcome)"));
  EXPECT_TRUE(contains(texts, "C (1 run)"));
  EXPECT_TRUE(contains(texts, "energy per task (kJ)"));
  // One error bar (A): its whisker and two caps. It spans the CI above and below the mean.
  const auto whiskers = group(*paper.root, "error-bars").all("line");
  ASSERT_EQ(whiskers.size(), 3U);
  const auto bars = group(*paper.root, "bars").all("rect");
  ASSERT_EQ(bars.size(), 3U);
  const double px_per_kj = number_attribute(*bars[0], "height") / 6.0;
  const double ci95_kj = student_t_975(2) * 1.0 / std::sqrt(3.0);
  EXPECT_NEAR(std::abs(number_attribute(*whiskers[0], "y2") - number_attribute(*whiskers[0], "y1")),
              2.0 * ci95_kj * px_per_kj, 0.05);

  const auto shift = parse_xml(figures[1].second);
  ASSERT_TRUE(shift.ok()) << shift.problem;
  EXPECT_TRUE(contains(shift.root->texts(), "energy per order (kJ)"));
  EXPECT_EQ(group(*shift.root, "error-bars").all("line").size(), 3U);
}

TEST_F(ComparisonFigureTest, AnInterruptedBatchIsABarOfItsOwnInItsScenariosChart) {
  const std::int64_t interrupted = store().begin_batch(BatchInfo{"experiment", "paper", 2});
  store().finish_batch(interrupted, "interrupted");
  write_shift_hand_run(store(), {.seed = 1, .energy_j = 2000.0, .lead_s = {100.0}});
  write_shift_hand_run(store(), {.seed = 1, .energy_j = 4000.0, .lead_s = {100.0}, .batch_id = interrupted});
  const auto figures = comparison_figures(store(), ReportFilter{});
  ASSERT_EQ(figures.size(), 1U);
  const auto chart = parse_xml(figures[0].second);
  ASSERT_TRUE(chart.ok()) << chart.problem;
  EXPECT_TRUE(contains(chart.root->texts(),
                       "A (interrupted batch " + std::to_string(interrupted) + ") (1 run)"));
  EXPECT_EQ(group(*chart.root, "bars").all("rect").size(), 2U);
}

TEST_F(ComparisonFigureTest, ARunningBatchWhoseProcessIsGoneIsLabelledSoAsInTheTables) {
  // A child process begins a batch, stores a run in it and dies without
  // finishing it (as under kill -9): the batch stays `running`, its owner gone.
  const std::string db = (dir_ / "results.db").string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ResultStore own(db);
    const std::int64_t batch = own.begin_batch(BatchInfo{"experiment", "paper", 1});
    write_shift_hand_run(own, {.seed = 1, .energy_j = 4000.0, .lead_s = {100.0}, .batch_id = batch});
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto figures = comparison_figures(store(), ReportFilter{});
  ASSERT_EQ(figures.size(), 1U);
  const auto chart = parse_xml(figures[0].second);
  ASSERT_TRUE(chart.ok()) << chart.problem;
  EXPECT_TRUE(contains(chart.root->texts(), "A (running (process " + std::to_string(child) + " on " +
                                                *this_process().host + " gone) batch 1) (1 run)"));
}

TEST_F(ComparisonFigureTest, WriteComparisonFiguresWritesTheFilesAndFollowsTheFilter) {
  write_hand_run(store(), hand_run("A", 1, 10000.0, 2));
  write_hand_run(store(), hand_run("A", 1, 10000.0, 2, [](testing::HandRun& r) { r.scenario = "other"; }));
  const std::string out = (dir_ / "out").string();
  const auto written = write_comparison_figures(store(), ReportFilter{{}, {}, {"other"}, {}}, out);
  ASSERT_EQ(written.size(), 1U);
  EXPECT_EQ(written[0], (fs::path(out) / ("comparison_other_" + key8("other") + ".svg")).string());
  EXPECT_TRUE(fs::exists(written[0]));
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1) << "no partial file left";
}

}  // namespace
}  // namespace agvsim
