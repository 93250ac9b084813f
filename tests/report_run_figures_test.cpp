// The report's figures of single runs: drawn only when asked for (the
// report's --run-figures, or runs named with --run), named by run, policy
// and scenario, with legends that fit the picture; route maps with a colour
// per AGV and rack stock on a fixed scale, congestion heat maps and Gantt
// charts of the AGVs' states.
#include "support/figure_store.hpp"

#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using test::group;
using test::mentions;
using test::shows;
using test::XmlElement;
using RunFiguresTest = test::FigureStoreTest;

// A traced run of `agvs` AGVs, homes alternating P1 and P2; AGV i goes home -> A -> R1 or C1.
struct FleetRun {
  RunResult result;
  std::vector<TraceEvent> events;
};

FleetRun fleet_run(std::size_t agvs) {
  FleetRun run;
  run.result = test::paper_run({1000.0, 2000.0, 3000.0});
  run.result.agvs.clear();
  double t = 0.0;
  auto add = [&](TraceKind kind, std::size_t agv, NodeIndex node) {
    TraceEvent e;
    e.time_s = t;
    t += 0.5;
    e.kind = kind;
    e.agv = agv;
    e.node = node;
    run.events.push_back(e);
  };
  for (std::size_t i = 0; i < agvs; ++i) {
    AgvRecord a;
    a.home_node = i % 2 == 0 ? test::kP1 : test::kP2;
    run.result.agvs.push_back(a);
    add(TraceKind::place, i, a.home_node);
    add(TraceKind::arrive, i, test::kA);
    add(TraceKind::arrive, i, i % 2 == 0 ? test::kR1 : test::kC1);
  }
  return run;
}

std::vector<std::string> strokes(const std::vector<const XmlElement*>& elements) {
  std::vector<std::string> out;
  for (const auto* e : elements) out.push_back(e->attribute("stroke"));
  return out;
}

TEST_F(RunFiguresTest, NoFigureOfASingleRunUnlessAskedForOrItsRunIsNamed) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  for (const auto& name : written(write_report_figures(store, {}, out_dir()))) {
    EXPECT_EQ(name.find("_run"), std::string::npos) << name;
  }
  fs::remove_all(out_dir());
  ReportFilter named;
  named.runs = {1, 2};  // run 2 has no trace, no conflicts and no time in its states: nothing of its own
  EXPECT_TRUE(draws_run_figures(named, {}));
  EXPECT_EQ(written(write_report_figures(store, named, out_dir())),
            (std::set<std::string>{"fig5_energy_by_goods.svg", "fig6_route_map_run1_dstar-lite_paper.svg",
                                   "congestion_run1_dstar-lite_paper.svg", "gantt_run1_dstar-lite_paper.svg"}));
}

TEST_F(RunFiguresTest, FileNamesSayPolicyAndScenarioInPlainCharacters) {
  ResultStore store((dir_ / "results.db").string());
  RunInfo info = paper_info("eps-maddpg", 1);
  info.scenario = "paper/tasks v2";
  info.params.emplace_back("epsilon", "0.05");
  const auto events = test::trace();
  store.write_run(info, test::traced_run({1.0, 2.0, 3.0}), test::map_layout(), test::three_goods(), &events);
  const auto names = write_all(store);
  EXPECT_TRUE(names.contains("fig6_route_map_run1_eps-maddpg-0.05_paper-tasks-v2.svg"));
  EXPECT_TRUE(names.contains("congestion_run1_eps-maddpg-0.05_paper-tasks-v2.svg"));
  EXPECT_TRUE(names.contains("gantt_run1_eps-maddpg-0.05_paper-tasks-v2.svg"));
  const std::regex plain("[A-Za-z0-9._-]+");
  for (const auto& name : names) EXPECT_TRUE(std::regex_match(name, plain)) << name;
}

TEST_F(RunFiguresTest, ARouteMapGivesEachOfThreeAgvsItsOwnColourAndItsLegendFits) {
  ResultStore store((dir_ / "results.db").string());
  const FleetRun run = fleet_run(3);
  store.write_run(paper_info("reserve", 1), run.result, test::map_layout(), test::three_goods(), &run.events);
  write_all(store);
  const auto xml = figure("fig6_route_map_run1_reserve_paper.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto colours = strokes(group(*xml.root, "routes").all("polyline"));
  ASSERT_EQ(colours.size(), 3U);
  EXPECT_EQ(std::set<std::string>(colours.begin(), colours.end()).size(), 3U) << "three AGVs, three colours";
  const auto& legend = group(*xml.root, "route-legend");
  EXPECT_EQ(strokes(legend.all("line")), colours) << "the legend's lines are the routes' colours, in order";
  EXPECT_TRUE(shows(legend, "AGV 3 (3 stops)"));
  // The map of a 4 m warehouse is smaller than its legends: the picture grows to hold them.
  EXPECT_GT(test::expect_inside_view_box(*xml.root), 0U);
}

TEST_F(RunFiguresTest, AManyAgvRouteMapSharesColoursByGroupAndTheLegendSaysSo) {
  ResultStore store((dir_ / "results.db").string());
  const FleetRun run = fleet_run(12);
  store.write_run(paper_info("reserve", 1), run.result, test::map_layout(), test::three_goods(), &run.events);
  write_all(store);
  const auto xml = figure("fig6_route_map_run1_reserve_paper.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto colours = strokes(group(*xml.root, "routes").all("polyline"));
  ASSERT_EQ(colours.size(), 12U);
  EXPECT_EQ(std::set<std::string>(colours.begin(), colours.end()).size(), 6U) << "two AGVs per colour";
  EXPECT_EQ(colours[0], colours[1]);
  EXPECT_NE(colours[1], colours[2]);
  const auto& legend = group(*xml.root, "route-legend");
  EXPECT_TRUE(shows(legend, "AGV routes (12, up to 2 per colour)"));
  EXPECT_TRUE(shows(legend, "AGVs 1-2 (2 AGVs)"));
  EXPECT_TRUE(shows(legend, "AGVs 11-12 (2 AGVs)"));
  EXPECT_EQ(legend.all("line").size(), 6U);
  EXPECT_GT(test::expect_inside_view_box(*xml.root), 0U);
}

TEST_F(RunFiguresTest, RackStockColoursAreOnTheCapacitysScaleNotTheRunsFullest) {
  ResultStore store((dir_ / "results.db").string());
  const auto events = test::trace();
  RunInfo info = paper_info("shortest", 1);
  info.params.clear();  // no recorded capacity: the engine's default of 10
  RunResult half = test::traced_run({1.0, 1.0, 1.0});
  half.rack_fill = {{0.0, test::kR1, 5}};  // never more than 5: the old maps called it full
  store.write_run(info, half, test::map_layout(), test::three_goods(), &events);
  RunResult emptied = half;
  emptied.rack_fill = {{0.0, test::kR1, 10}, {30.0, test::kR1, 5}};
  store.write_run(paper_info("reserve", 1), emptied, test::map_layout(), test::three_goods(), &events);
  RunInfo large = paper_info("dstar-lite", 1);
  large.params = {{"stock_default_capacity", "40"}};
  store.write_run(large, half, test::map_layout(), test::three_goods(), &events);
  write_all(store);
  const auto rack = [&](const std::string& name) {
    const auto xml = figure(name);
    EXPECT_TRUE(xml.ok()) << name << ": " << xml.problem;
    if (!xml.ok()) return std::string();
    const auto racks = group(*xml.root, "rack-stock").all("rect");
    EXPECT_EQ(racks.size(), 1U) << name;
    return racks.empty() ? std::string() : racks.front()->attribute("fill");
  };
  const std::string half_colour = rack("fig6_route_map_run1_shortest_paper.svg");
  EXPECT_EQ(half_colour, rack("fig6_route_map_run2_reserve_paper.svg")) << "5 of 10 in both runs";
  EXPECT_NE(half_colour, "#b2182b") << "half full is not full";
  EXPECT_NE(rack("fig6_route_map_run3_dstar-lite_paper.svg"), half_colour) << "5 of 40 is less full";
  const auto xml = figure("fig6_route_map_run3_dstar-lite_paper.svg");
  ASSERT_TRUE(xml.ok());
  EXPECT_TRUE(shows(group(*xml.root, "route-legend"), "Rack stock at the end (capacity 40)"));
}

TEST_F(RunFiguresTest, ACongestionMapColoursTheNodesAndAislesWhereAgvsWaited) {
  ResultStore store((dir_ / "results.db").string());
  RunResult run = test::traced_run({1.0, 1.0, 1.0});  // 3 s waited at A, 1 s at R1
  run.conflicts.push_back({30.0, ConflictKind::head_on, 0, 1, test::kP1, 0, 100.0});  // aisle 0: A-P1
  run.conflicts_by_kind = {2, 2, 0};
  store.write_run(paper_info("shortest", 1), run, test::map_layout(), test::three_goods());
  write_all(store);
  const auto xml = figure("congestion_run1_shortest_paper.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto nodes = group(*xml.root, "nodes").all("circle");  // the layout's nodes, in index order
  const auto at = [](const XmlElement* e) { return e->attribute("cx") + "," + e->attribute("cy"); };
  std::map<std::string, std::string> fill_at;  // position -> colour of the heat spot there
  for (const auto* spot : group(*xml.root, "congestion-nodes").all("circle")) fill_at[at(spot)] = spot->attribute("fill");
  ASSERT_EQ(fill_at.size(), 3U) << "A, R1 and P1";
  EXPECT_EQ(fill_at[at(nodes[test::kA])], "#fed976") << "A: 3 s, in 1-10 s";
  EXPECT_EQ(fill_at[at(nodes[test::kR1])], "#fed976") << "R1: 1 s, in 1-10 s";
  EXPECT_EQ(fill_at[at(nodes[test::kP1])], "#fd8d3c") << "P1: 100 s, in 1-5 min";
  EXPECT_EQ(fill_at.count(at(nodes[test::kD1])), 0U) << "nobody waited at D1";
  const auto aisles = group(*xml.root, "congestion-aisles").all("line");
  ASSERT_EQ(aisles.size(), 1U);
  EXPECT_EQ(aisles.front()->attribute("stroke"), "#fd8d3c");
  EXPECT_EQ(aisles.front()->attribute("x1") + "," + aisles.front()->attribute("y1"), at(nodes[test::kA]));
  EXPECT_EQ(aisles.front()->attribute("x2") + "," + aisles.front()->attribute("y2"), at(nodes[test::kP1]));
  const auto& legend = group(*xml.root, "congestion-legend");
  EXPECT_TRUE(shows(legend, "4 conflicts, 104.0 s waited"));
  EXPECT_TRUE(shows(legend, "node P1: 100.0 s (the most)"));
  EXPECT_TRUE(shows(legend, "aisle A-P1: 100.0 s (the most)"));
  EXPECT_GT(test::expect_inside_view_box(*xml.root), 0U);
}

double attribute_of(const XmlElement* e, const char* key) { return std::stod(e->attribute(key)); }

TEST_F(RunFiguresTest, AGanttChartHasARowPerAgvWithItsStatesInTimeOrder) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  write_all(store);
  const auto xml = figure("gantt_run1_dstar-lite_paper.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto& rows = group(*xml.root, "gantt-rows");
  ASSERT_EQ(rows.all("g").size(), 3U) << "the rows' group and one per AGV";
  EXPECT_TRUE(shows(group(rows, "agv-1"), "AGV 1"));
  // AGV 2 parked until its wait at 6 s, blocked until it reached A at 7 s, then idle to the end (100 s).
  const auto spans = group(rows, "agv-2").all("rect");
  ASSERT_EQ(spans.size(), 3U);
  EXPECT_EQ(spans[0]->attribute("fill"), "#bbbbbb");
  EXPECT_EQ(spans[1]->attribute("fill"), "#D55E00");
  EXPECT_EQ(spans[2]->attribute("fill"), "#F0E442");
  for (std::size_t i = 1; i < spans.size(); ++i) {
    EXPECT_NEAR(attribute_of(spans[i - 1], "x") + attribute_of(spans[i - 1], "width"), attribute_of(spans[i], "x"),
                0.02);
  }
  EXPECT_NEAR(attribute_of(spans[1], "width") * 100.0,
              attribute_of(spans[0], "width") + attribute_of(spans[1], "width") + attribute_of(spans[2], "width"),
              0.5)
      << "1 s of 100";
  EXPECT_TRUE(shows(group(*xml.root, "legend"), "blocked: 1 s"));
  EXPECT_TRUE(mentions(*xml.root, "from the trace"));
  EXPECT_GT(test::expect_inside_view_box(*xml.root), 0U);
}

TEST_F(RunFiguresTest, AGanttChartWithoutATraceLaysEachAgvsStateTimesEndToEnd) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  write_all(store);
  const auto xml = figure("gantt_run7_dstar-lite_shift.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_TRUE(mentions(*xml.root, "no trace"));
  const auto& rows = group(*xml.root, "gantt-rows");
  // AGV 1: moving 1000 s, loaded 800, servicing 300, parked 400, charging 1200 (agv_states), in that order.
  std::vector<std::string> fills;
  for (const auto* span : group(rows, "agv-1").all("rect")) fills.push_back(span->attribute("fill"));
  EXPECT_EQ(fills, (std::vector<std::string>{"#56B4E9", "#0072B2", "#009E73", "#bbbbbb", "#CC79A7"}));
  EXPECT_EQ(group(rows, "agv-2").all("rect").size(), 4U);
  EXPECT_TRUE(shows(group(*xml.root, "legend"), "charging: 1200 s"));
  EXPECT_GT(test::expect_inside_view_box(*xml.root), 0U);
}

}  // namespace
}  // namespace agvsim
