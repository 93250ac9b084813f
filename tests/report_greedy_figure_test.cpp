// The chart beside the paper's Figure 4: tasks completed in the greedy
// evaluations during training (fig4_greedy_tasks_<learner>.svg, one per
// learner as Figure 4 is), one line per training run that has evaluations,
// its best evaluation ringed, written by
// write_report_figures (and so by `agvsim report --out`) only when the store
// has evaluations.
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/figures.hpp"

#include "io_test_files.hpp"
#include "support/report_store.hpp"
#include "support/xml_check.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using test::group;
using test::parse_xml;
using test::ScratchFolder;
using test::XmlElement;
using test::XmlResult;
using testing::hand_run;
using testing::HandRun;
using testing::write_hand_run;
using testing::write_hand_training;

struct Evaluation {
  std::size_t after_episodes;
  std::size_t tasks_completed;
  bool best;
};

void write_evaluations(ResultStore& store, std::int64_t training_run, const std::vector<Evaluation>& evaluations) {
  for (const Evaluation& e : evaluations) {
    TrainingEvaluationRow row;
    row.after_episodes = e.after_episodes;
    row.tasks_completed = e.tasks_completed;
    row.status = "completed";
    row.best = e.best;
    store.write_training_evaluation(training_run, row);
  }
}

class GreedyFigureTest : public ::testing::Test {
 protected:
  std::string out_dir() const { return scratch_.path("figures"); }

  // Training run 1 (qlearning) kept its evaluation after 2 episodes; 2
  // (maddpg) recorded none kept, its best so far last after 1 episode; 3
  // (eps-maddpg) has episodes but no evaluations, as every training run
  // stored before schema version 4. Run 1 is a greedy run of training run 2.
  void fill(ResultStore& store) const {
    const auto q = write_hand_training(store, "qlearning", 3, {-3.0, -2.0, -1.0});
    write_evaluations(store, q, {{0, 0, true}, {2, 2, true}, {3, 1, false}});
    store.set_training_best(q, 2);
    const auto m = write_hand_training(store, "maddpg", 4, {-5.0, -4.0, -3.0});
    write_evaluations(store, m, {{0, 1, true}, {1, 3, true}, {3, 3, false}});
    write_hand_training(store, "eps-maddpg", 5, {-1.0});
    write_hand_run(store, hand_run("maddpg", 4, 10.0, 1,
                                   [&](HandRun& r) { r.params = {{"training_run", std::to_string(m)}}; }));
  }

  std::set<std::string> write(const ResultStore& store, const ReportFilter& filter = {}) const {
    std::set<std::string> names;
    for (const auto& path : write_report_figures(store, filter, out_dir())) {
      names.insert(fs::path(path).filename().string());
    }
    return names;
  }

  XmlResult figure(const std::string& name) const {
    std::ifstream in(fs::path(out_dir()) / name);
    std::stringstream text;
    text << in.rdbuf();
    return parse_xml(text.str());
  }

  ScratchFolder scratch_;
};

// "x,y" of each point of a polyline, as the SVG writes them.
std::vector<std::string> points_of(const XmlElement& polyline) {
  std::vector<std::string> points;
  std::istringstream in(polyline.attribute("points"));
  for (std::string point; in >> point;) points.push_back(point);
  return points;
}

std::vector<const XmlElement*> lines_of(const XmlElement& root) { return group(root, "series").all("polyline"); }

// The subtitle of a chart with one line names it.
bool names_line(const XmlElement& root, const std::string& label) {
  const auto texts = root.texts();
  return std::any_of(texts.begin(), texts.end(), [&](const std::string& t) { return t.ends_with(": " + label); });
}

TEST_F(GreedyFigureTest, HasAChartPerLearnerWithEvaluationsLabelledAsInFigure4) {
  ResultStore store(scratch_.path("results.db"));
  fill(store);
  const auto names = write(store);
  EXPECT_EQ(names, (std::set<std::string>{"fig4_reward_convergence_qlearning.svg", "fig4_reward_convergence_maddpg.svg",
                                          "fig4_reward_convergence_eps-maddpg.svg", "fig4_greedy_tasks_qlearning.svg",
                                          "fig4_greedy_tasks_maddpg.svg", "fig5_energy_by_goods.svg"}))
      << "training run 3 (eps-maddpg) has no evaluations";
  for (const auto& [learner, label] : {std::pair{"qlearning", "qlearning \u03b5=0.1 seed 3 (#1)"},
                                       std::pair{"maddpg", "maddpg \u03b5=0.1 seed 4 (#2)"}}) {
    const auto greedy = figure(fmt::format("fig4_greedy_tasks_{}.svg", learner));
    ASSERT_TRUE(greedy.ok()) << greedy.problem;
    const auto lines = lines_of(*greedy.root);
    ASSERT_EQ(lines.size(), 1U) << learner;
    EXPECT_EQ(points_of(*lines[0]).size(), 3U) << learner;
    EXPECT_TRUE(names_line(*greedy.root, label)) << learner;
    // Figure 4 names the same run the same way.
    const auto rewards = figure(fmt::format("fig4_reward_convergence_{}.svg", learner));
    ASSERT_TRUE(rewards.ok()) << rewards.problem;
    EXPECT_TRUE(names_line(*rewards.root, label)) << learner;
    const auto texts = greedy.root->texts();
    EXPECT_NE(std::find(texts.begin(), texts.end(), "tasks completed (tasks)"), texts.end());
    EXPECT_NE(std::find(texts.begin(), texts.end(), "training episodes before the evaluation (number)"), texts.end());
  }
}

TEST_F(GreedyFigureTest, RingsTheKeptEvaluationElseTheLastBestSoFar) {
  ResultStore store(scratch_.path("results.db"));
  fill(store);
  write(store);
  // Run 1 (qlearning) kept the evaluation after 2 episodes (its 2nd point);
  // run 2 (maddpg) kept none, and its last best so far is after 1 episode
  // (also its 2nd point).
  for (const auto* learner : {"qlearning", "maddpg"}) {
    const auto xml = figure(fmt::format("fig4_greedy_tasks_{}.svg", learner));
    ASSERT_TRUE(xml.ok()) << xml.problem;
    const auto lines = lines_of(*xml.root);
    ASSERT_EQ(lines.size(), 1U);
    const auto rings = group(*xml.root, "rings").all("circle");
    ASSERT_EQ(rings.size(), 1U) << "one ring per line";
    EXPECT_EQ(rings[0]->attribute("cx") + "," + rings[0]->attribute("cy"), points_of(*lines[0]).at(1)) << learner;
    EXPECT_EQ(rings[0]->attribute("stroke"), lines[0]->attribute("stroke")) << "the ring has its line's colour";
  }
  // More tasks is higher up: run 1 went from 0 to 2 tasks.
  const auto xml = figure("fig4_greedy_tasks_qlearning.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto line = lines_of(*xml.root).front();
  const auto y_of = [](const std::string& point) { return std::stod(point.substr(point.find(',') + 1)); };
  EXPECT_GT(y_of(points_of(*line).at(0)), y_of(points_of(*line).at(1)));
}

TEST_F(GreedyFigureTest, TrainingWithoutEvaluationsDrawsNoGreedyChart) {
  ResultStore store(scratch_.path("results.db"));
  write_hand_training(store, "qlearning", 1, {-2.0, -1.0});
  EXPECT_EQ(write(store), (std::set<std::string>{"fig4_reward_convergence_qlearning.svg"}));
}

TEST_F(GreedyFigureTest, TheReportsFiltersKeepTheirTrainingRuns) {
  ResultStore store(scratch_.path("results.db"));
  fill(store);
  ReportFilter by_policy;
  by_policy.policies = {"qlearning"};
  EXPECT_EQ(write(store, by_policy),
            (std::set<std::string>{"fig4_reward_convergence_qlearning.svg", "fig4_greedy_tasks_qlearning.svg"}));
  const auto qlearning = figure("fig4_greedy_tasks_qlearning.svg");
  ASSERT_TRUE(qlearning.ok()) << qlearning.problem;
  EXPECT_EQ(lines_of(*qlearning.root).size(), 1U);
  // One line has no legend: the subtitle names it.
  EXPECT_EQ(qlearning.root->find_group("legend"), nullptr);
  EXPECT_TRUE(names_line(*qlearning.root, "qlearning \u03b5=0.1 seed 3 (#1)"));

  fs::remove_all(out_dir());
  ReportFilter by_run;
  by_run.runs = {1};  // the greedy run of training run 2
  ASSERT_TRUE(write(store, by_run).contains("fig4_greedy_tasks_maddpg.svg"));
  const auto maddpg = figure("fig4_greedy_tasks_maddpg.svg");
  ASSERT_TRUE(maddpg.ok()) << maddpg.problem;
  ASSERT_EQ(lines_of(*maddpg.root).size(), 1U);
  EXPECT_EQ(points_of(*lines_of(*maddpg.root).front()).size(), 3U);

  fs::remove_all(out_dir());
  ReportFilter nobody;
  nobody.policies = {"shortest"};
  for (const auto& name : write(store, nobody)) EXPECT_FALSE(name.starts_with("fig4_")) << name;
}

}  // namespace
}  // namespace agvsim
