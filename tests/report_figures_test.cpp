// write_report_figures on a hand-made store: which files it writes for which
// data, that each is well-formed SVG showing the expected series and labels,
// and that the report's filter leaves the other runs out. The per-run
// figures' own tests are in report_run_figures_test.cpp.
#include "support/figure_store.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using test::group;
using test::mentions;
using test::shows;
using test::XmlElement;
using ReportFiguresTest = test::FigureStoreTest;

TEST_F(ReportFiguresTest, WritesTheComparisonFiguresAndFigure4PerLearnerByDefault) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  // No figure of a single run unless asked for: a store of many runs would bury these.
  EXPECT_EQ(written(write_report_figures(store, {}, out_dir())),
            (std::set<std::string>{"fig4_reward_convergence_qlearning.svg", "fig4_reward_convergence_eps-maddpg.svg",
                                   "fig4_greedy_tasks_eps-maddpg.svg", "fig5_energy_by_goods.svg"}));
}

TEST_F(ReportFiguresTest, WritesEachFigureTheStoreHasDataForWithRunFigures) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  const auto names = write_all(store);
  // Per run: the first of each policy and scenario. No route or congestion
  // map for run 5: its layout cannot be loaded; no Gantt chart for run 6:
  // its AGVs' times are all 0 and it has no trace.
  EXPECT_EQ(names,
            (std::set<std::string>{
                "fig4_reward_convergence_qlearning.svg", "fig4_reward_convergence_eps-maddpg.svg",
                "fig4_greedy_tasks_eps-maddpg.svg", "fig5_energy_by_goods.svg",
                "fig6_route_map_run1_dstar-lite_paper.svg", "fig6_route_map_run3_shortest_paper.svg",
                "congestion_run1_dstar-lite_paper.svg", "congestion_run3_shortest_paper.svg",
                "gantt_run1_dstar-lite_paper.svg", "gantt_run3_shortest_paper.svg", "gantt_run5_reserve_paper.svg",
                "gantt_run7_dstar-lite_shift.svg", "shift_orders_per_hour_run7_dstar-lite_shift.svg",
                "shift_energy_per_hour_run7_dstar-lite_shift.svg", "shift_battery_run7_dstar-lite_shift.svg",
                "shift_utilisation_run7_dstar-lite_shift.svg"}));
  for (const auto& name : names) {
    const auto xml = figure(name);
    ASSERT_TRUE(xml.ok()) << name << ": " << xml.problem;
    SCOPED_TRACE(name);
    EXPECT_GT(test::expect_inside_view_box(*xml.root), 0U);
  }
}

TEST_F(ReportFiguresTest, Figure4HasAChartPerLearnerEachOnItsOwnEpisodeAxis) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  write_report_figures(store, {}, out_dir());
  const auto qlearning = figure("fig4_reward_convergence_qlearning.svg");
  const auto maddpg = figure("fig4_reward_convergence_eps-maddpg.svg");
  ASSERT_TRUE(qlearning.ok()) << qlearning.problem;
  ASSERT_TRUE(maddpg.ok()) << maddpg.problem;
  const auto q_lines = group(*qlearning.root, "series").all("polyline");
  const auto m_lines = group(*maddpg.root, "series").all("polyline");
  ASSERT_EQ(q_lines.size(), 1U);
  ASSERT_EQ(m_lines.size(), 1U);
  const auto points_of = [](const XmlElement* line) {
    std::vector<double> xs;
    std::istringstream in(line->attribute("points"));
    for (std::string point; in >> point;) xs.push_back(std::stod(point.substr(0, point.find(','))));
    return xs;
  };
  const auto q = points_of(q_lines.front());
  const auto m = points_of(m_lines.front());
  ASSERT_EQ(q.size(), 3U) << "three episodes";
  ASSERT_EQ(m.size(), 2U) << "two episodes";
  // 3 and 2 episodes each span their own chart's width: on a shared axis the
  // shorter run would end two thirds of the way along.
  EXPECT_DOUBLE_EQ(q.front(), m.front());
  EXPECT_DOUBLE_EQ(q.back(), m.back());
  // One line per chart: the subtitle names it, with learner and epsilon.
  EXPECT_TRUE(mentions(*qlearning.root, "qlearning \u03b5=0.1 seed 1 (#1)"));
  EXPECT_TRUE(mentions(*maddpg.root, "eps-maddpg \u03b5=0.05 seed 2 (#2)"));
  EXPECT_TRUE(mentions(*maddpg.root, "Reward per training episode, eps-maddpg"));
  EXPECT_TRUE(shows(*qlearning.root, "training episode (number, from 0)"));
}

TEST_F(ReportFiguresTest, Figure5ShowsMeanEnergyPerPolicyAndKindWithErrorBarsOverSeeds) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  write_report_figures(store, {}, out_dir());
  const auto xml = figure("fig5_energy_by_goods.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  for (const auto* category : {"dstar-lite", "shortest", "reserve", "eps-maddpg(0.05)"}) {
    EXPECT_TRUE(shows(*xml.root, category)) << category;
  }
  EXPECT_FALSE(mentions(*xml.root, "run 7")) << "the shift is not a paper run";
  EXPECT_EQ(group(*xml.root, "legend").texts(),
            (std::vector<std::string>{"goods delivered", "goods transported", "goods relocated"}));
  EXPECT_TRUE(shows(*xml.root, "total energy of the fleet (kJ)"));
  // Delivered (first series): dstar-lite's mean is 2 kJ, shortest's 4 kJ.
  const auto bars = group(*xml.root, "bars").all("rect");
  ASSERT_EQ(bars.size(), 12u);  // 4 policies x 3 kinds
  EXPECT_NEAR(std::stod(bars[1]->attribute("height")) / std::stod(bars[0]->attribute("height")), 2.0, 0.01);
  // Error bars where two seeds differ: dstar-lite delivered and relocated
  // (shortest's seeds agree: a zero-width interval draws nothing).
  EXPECT_EQ(group(*xml.root, "error-bars").all("line").size(), 2u * 3u);
}

TEST_F(ReportFiguresTest, Figure6DrawsTheRoutesAndMarksConflictsDeadlocksAndRackStock) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  write_all(store);
  const auto xml = figure("fig6_route_map_run1_dstar-lite_paper.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_EQ(group(*xml.root, "routes").all("polyline").size(), 2u);
  const auto conflicts = group(*xml.root, "conflicts").all("circle");
  ASSERT_EQ(conflicts.size(), 2u);  // A (2) and R1 (1), in node order
  const auto radius = [](const XmlElement* c) { return std::stod(c->attribute("r")); };
  EXPECT_NE(radius(conflicts[0]), radius(conflicts[1]));
  EXPECT_EQ(group(*xml.root, "deadlocks").all("polyline").size(), 1u);
  const auto racks = group(*xml.root, "rack-stock").all("rect");
  ASSERT_EQ(racks.size(), 1u);
  EXPECT_EQ(racks.front()->attribute("fill"), "#b2182b") << "R1 ends at its capacity of 10: full";
  const auto& legend = group(*xml.root, "route-legend");
  EXPECT_TRUE(shows(legend, "AGV 1 (5 stops)"));
  EXPECT_TRUE(shows(legend, "AGV 2 (3 stops)"));
  EXPECT_TRUE(shows(legend, "conflicts: 3, at most 2 at a node"));
  EXPECT_TRUE(shows(legend, "deadlocks: 1"));
  EXPECT_TRUE(mentions(*xml.root, "run 1 (dstar-lite, paper)"));
}

TEST_F(ReportFiguresTest, ShiftChartsShowHoursBatteriesAndStates) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  write_all(store);

  const auto orders = figure("shift_orders_per_hour_run7_dstar-lite_shift.svg");
  ASSERT_TRUE(orders.ok()) << orders.problem;
  EXPECT_TRUE(shows(*orders.root, "orders completed (orders/h)"));
  EXPECT_TRUE(shows(*orders.root, "time into the shift (h)"));

  const auto energy = figure("shift_energy_per_hour_run7_dstar-lite_shift.svg");
  ASSERT_TRUE(energy.ok()) << energy.problem;
  // The shift ends at 3700 s: two hours; both orders completed in the first.
  EXPECT_TRUE(shows(*energy.root, "0-1"));
  EXPECT_TRUE(shows(*energy.root, "1-2"));
  EXPECT_EQ(group(*energy.root, "bars").all("rect").size(), 2u);

  const auto battery = figure("shift_battery_run7_dstar-lite_shift.svg");
  ASSERT_TRUE(battery.ok()) << battery.problem;
  EXPECT_EQ(group(*battery.root, "series").all("polyline").size(), 3u);  // 2 AGVs and the mean
  EXPECT_EQ(group(*battery.root, "legend").texts(), (std::vector<std::string>{"AGV 1", "AGV 2", "fleet mean"}));
  EXPECT_TRUE(shows(*battery.root, "state of charge (%)"));

  const auto states = figure("shift_utilisation_run7_dstar-lite_shift.svg");
  ASSERT_TRUE(states.ok()) << states.problem;
  for (const auto* bar : {"AGV 1", "AGV 2", "fleet (2)"}) EXPECT_TRUE(shows(*states.root, bar)) << bar;
  // Only the states some AGV was in.
  EXPECT_EQ(group(*states.root, "legend").texts(),
            (std::vector<std::string>{"moving", "loaded", "servicing", "parked", "charging", "broken", "flat"}));
  EXPECT_TRUE(shows(*states.root, "share of time (%)"));
}

TEST_F(ReportFiguresTest, APolicyFilterLeavesTheOtherPoliciesOut) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  ReportFilter filter;
  filter.policies = {"shortest"};
  const auto names = write_all(store, filter);
  EXPECT_EQ(names, (std::set<std::string>{"fig5_energy_by_goods.svg", "fig6_route_map_run3_shortest_paper.svg",
                                          "congestion_run3_shortest_paper.svg", "gantt_run3_shortest_paper.svg"}));
  const auto xml = figure("fig5_energy_by_goods.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_TRUE(shows(*xml.root, "shortest"));
  EXPECT_FALSE(shows(*xml.root, "dstar-lite"));
}

TEST_F(ReportFiguresTest, ARunFilterKeepsThoseRunsAndTheirTraining) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  ReportFilter filter;
  filter.runs = {6};
  const auto names = written(write_report_figures(store, filter, out_dir()));
  EXPECT_EQ(names, (std::set<std::string>{"fig4_reward_convergence_eps-maddpg.svg", "fig4_greedy_tasks_eps-maddpg.svg",
                                          "fig5_energy_by_goods.svg"}));
  const auto fig4 = figure("fig4_reward_convergence_eps-maddpg.svg");
  ASSERT_TRUE(fig4.ok()) << fig4.problem;
  EXPECT_EQ(group(*fig4.root, "series").all("polyline").size(), 1u);
  EXPECT_TRUE(mentions(*fig4.root, "eps-maddpg \u03b5=0.05"));
}

TEST_F(ReportFiguresTest, FilterValuesAreDataNotSql) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  ReportFilter filter;
  filter.policies = {"x' OR '1'='1"};
  EXPECT_TRUE(write_all(store, filter).empty());
}

TEST_F(ReportFiguresTest, AnEmptyStoreWritesNothing) {
  ResultStore store((dir_ / "results.db").string());
  EXPECT_TRUE(write_all(store).empty());
}

}  // namespace
}  // namespace agvsim
