// write_report_figures on a hand-made store: which files it writes for which
// data, that each is well-formed SVG showing the expected series and labels,
// and that the report's filter leaves the other runs out.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/figures.hpp"

#include "support/shift_run.hpp"
#include "support/xml_check.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using test::kA;
using test::kC1;
using test::kD1;
using test::kP1;
using test::kP2;
using test::kR1;
using test::group;
using test::parse_xml;
using test::XmlElement;
using test::XmlResult;

// The shift fixture's nodes moved 2 m north (W1 sat south of the origin),
// with aisles as long as the straight lines between them, so that
// load_layout accepts the folder written for the maps.
Layout map_layout() {
  Layout layout;
  const Layout shift = test::shift_layout();
  for (Node node : shift.nodes()) {
    node.position.y_m += 2.0;
    layout.add_node(node);
  }
  for (const NodeIndex n : {kP1, kP2, kR1, kD1, kC1, test::kW1}) {
    layout.add_aisle({kA, n, distance_m(layout.node(kA).position, layout.node(n).position)});
  }
  return layout;
}

// T1 delivered, T2 transported, T3 relocated: the paper's three kinds of goods.
std::vector<Task> three_goods() {
  std::vector<Task> tasks;
  for (const auto& [id, type] : {std::pair{"T1", TaskType::delivered}, std::pair{"T2", TaskType::transported},
                                 std::pair{"T3", TaskType::relocated}}) {
    Task t;
    t.id = id;
    t.type = type;
    t.load_name = "R1";
    t.unload_name = "D1";
    t.load_nodes = {kR1};
    t.unload_nodes = {kD1};
    tasks.push_back(t);
  }
  return tasks;
}

// A single wave of two AGVs; task i used energy_j[i].
RunResult paper_run(const std::vector<double>& energy_j) {
  RunResult r;
  r.makespan_s = 90.0;
  r.end_s = 100.0;
  r.tasks_completed = 3;
  for (std::size_t i = 0; i < energy_j.size(); ++i) {
    TaskRecord t = test::served(i, i % 2, 0.0, 1.0, 30.0 * static_cast<double>(i + 1));
    t.energy_j = energy_j[i];
    r.total_energy_j += energy_j[i];
    r.tasks.push_back(t);
  }
  AgvRecord a1, a2;
  a1.home_node = kP1;
  a2.home_node = kP2;
  r.agvs = {a1, a2};
  return r;
}

// Traced runs also had AGVs in each other's way: two conflicts at A, one at R1, a deadlock at A.
RunResult traced_run(const std::vector<double>& energy_j) {
  RunResult r = paper_run(energy_j);
  r.conflicts = {{10.0, ConflictKind::vertex, 1, 0, kA, kNoAisle, 1.0},
                 {12.0, ConflictKind::head_on, 0, 1, kA, kNoAisle, 2.0},
                 {20.0, ConflictKind::vertex, 1, 0, kR1, kNoAisle, 1.0}};
  r.conflicts_by_kind = {2, 1, 0};
  r.deadlocks = {{15.0, {0, 1}, kA, 16.0, std::size_t{1}, "back-off"}};
  r.rack_fill = {{0.0, kR1, 5}, {30.0, kR1, 10}};
  // The engine samples batteries in every run: that alone makes no shift.
  r.dispatcher = "fixed";
  r.samples = {{0.0, {1.0, 1.0}, 0, 0}, {60.0, {0.9, 0.95}, 0, 0}};
  return r;
}

// AGV 1: P1 -> A -> R1 -> A -> D1 (5 stops); AGV 2: P2 -> A -> C1 (3 stops).
std::vector<TraceEvent> trace() {
  std::vector<TraceEvent> events;
  double t = 0.0;
  auto add = [&](TraceKind kind, std::size_t agv, NodeIndex node) {
    TraceEvent e;
    e.time_s = t;
    t += 1.0;
    e.kind = kind;
    e.agv = agv;
    e.node = node;
    events.push_back(e);
  };
  add(TraceKind::place, 0, kP1);
  add(TraceKind::place, 1, kP2);
  for (const NodeIndex n : {kA, kR1, kA, kD1}) add(TraceKind::arrive, 0, n);
  add(TraceKind::wait_begin, 1, kP2);
  for (const NodeIndex n : {kA, kC1}) add(TraceKind::arrive, 1, n);
  return events;
}

class ReportFiguresTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_report_figures_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_layout_folder(map_layout(), layout_dir());
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string layout_dir() const { return (dir_ / "layout").string(); }
  std::string out_dir() const { return (dir_ / "figures").string(); }

  RunInfo paper_info(const std::string& policy, std::uint64_t seed) const {
    RunInfo info;
    info.policy = policy;
    info.layout = layout_dir();
    info.tasks_file = "tasks.csv";
    info.seed = seed;
    info.energy_preset = "paper";
    info.scenario = "paper";
    info.params = {{"stock_default_capacity", "10"}};
    return info;
  }

  // Runs 1-2 dstar-lite, 3-4 shortest (the first of each traced), 5 a traced
  // run whose layout is gone, 6 an eps-maddpg evaluation of training run 2,
  // 7 a shift; training runs 1 (qlearning, 3 episodes) and 2 (eps-maddpg, 2,
  // with greedy evaluations after 0 and 2 episodes).
  void fill(ResultStore& store) const {
    const auto goods = three_goods();
    const auto layout = map_layout();
    const auto events = trace();
    store.write_run(paper_info("dstar-lite", 1), traced_run({1000.0, 2000.0, 3000.0}), layout, goods, &events);
    store.write_run(paper_info("dstar-lite", 2), paper_run({3000.0, 2000.0, 1000.0}), layout, goods);
    store.write_run(paper_info("shortest", 1), traced_run({4000.0, 4000.0, 4000.0}), layout, goods, &events);
    store.write_run(paper_info("shortest", 2), paper_run({4000.0, 4000.0, 4000.0}), layout, goods);
    RunInfo lost = paper_info("reserve", 1);
    lost.layout = (dir_ / "no-such-layout").string();
    store.write_run(lost, traced_run({1.0, 1.0, 1.0}), layout, goods, &events);

    const std::int64_t q = store.begin_training_run({"qlearning", 1, 3, 0.1, layout_dir(), "tasks.csv", "", ""});
    for (std::size_t e = 0; e < 3; ++e) {
      TrainingEpisodeRow row;
      row.episode = e;
      row.reward = -100.0 + 40.0 * static_cast<double>(e);
      row.status = "completed";
      store.write_training_episode(q, row);
    }
    const std::int64_t m = store.begin_training_run({"eps-maddpg", 2, 2, 0.05, layout_dir(), "tasks.csv", "", ""});
    for (std::size_t e = 0; e < 2; ++e) {
      TrainingEpisodeRow row;
      row.episode = e;
      row.reward = -50.0;
      row.status = "completed";
      store.write_training_episode(m, row);
    }
    for (const std::size_t after : {0U, 2U}) {
      TrainingEvaluationRow row;
      row.after_episodes = after;
      row.tasks_completed = after;
      row.status = "completed";
      row.best = true;
      store.write_training_evaluation(m, row);
    }
    RunInfo evaluation = paper_info("eps-maddpg", 2);
    evaluation.params = {{"epsilon", "0.05"}, {"training_run", std::to_string(m)}};
    store.write_run(evaluation, paper_run({500.0, 500.0, 500.0}), layout, goods);
    test::write_shift(store);
  }

  std::set<std::string> written(const std::vector<std::string>& paths) const {
    std::set<std::string> names;
    for (const auto& p : paths) {
      EXPECT_EQ(fs::path(p).parent_path(), fs::path(out_dir()));
      names.insert(fs::path(p).filename().string());
    }
    std::set<std::string> on_disk;
    if (fs::exists(out_dir())) {
      for (const auto& entry : fs::directory_iterator(out_dir())) on_disk.insert(entry.path().filename().string());
    }
    EXPECT_EQ(names, on_disk);
    return names;
  }

  XmlResult figure(const std::string& name) const {
    std::ifstream in(fs::path(out_dir()) / name);
    std::stringstream text;
    text << in.rdbuf();
    return parse_xml(text.str());
  }

  fs::path dir_;
};

bool shows(const XmlElement& root, const std::string& text) {
  const auto texts = root.texts();
  return std::find(texts.begin(), texts.end(), text) != texts.end();
}

bool mentions(const XmlElement& root, const std::string& part) {
  for (const auto& t : root.texts()) {
    if (t.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST_F(ReportFiguresTest, WritesEachFigureTheStoreHasDataFor) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  const auto names = written(write_report_figures(store, {}, out_dir()));
  // No route map for run 5: its layout cannot be loaded.
  EXPECT_EQ(names, (std::set<std::string>{"fig4_reward_convergence.svg", "fig4_greedy_tasks.svg",
                                          "fig5_energy_by_goods.svg", "fig6_route_map_run1.svg",
                                          "fig6_route_map_run3.svg",
                                          "shift_orders_per_hour_run7.svg", "shift_energy_per_hour_run7.svg",
                                          "shift_battery_run7.svg", "shift_utilisation_run7.svg"}));
  for (const auto& name : names) {
    const auto xml = figure(name);
    EXPECT_TRUE(xml.ok()) << name << ": " << xml.problem;
  }
}

TEST_F(ReportFiguresTest, Figure4HasALineOfEpisodesPerTrainingRunNamedByLearnerAndEpsilon) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  write_report_figures(store, {}, out_dir());
  const auto xml = figure("fig4_reward_convergence.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  const auto lines = group(*xml.root, "series").all("polyline");
  ASSERT_EQ(lines.size(), 2u);
  const auto points = lines.front()->attribute("points");
  EXPECT_EQ(std::count(points.begin(), points.end(), ','), 3) << "three episodes: " << points;
  EXPECT_EQ(group(*xml.root, "legend").texts(),
            (std::vector<std::string>{"qlearning \u03b5=0.1 seed 1 (#1)", "eps-maddpg \u03b5=0.05 seed 2 (#2)"}));
  EXPECT_TRUE(shows(*xml.root, "training episode (number, from 0)"));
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
  write_report_figures(store, {}, out_dir());
  const auto xml = figure("fig6_route_map_run1.svg");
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
  EXPECT_TRUE(mentions(*xml.root, "run 1 (dstar-lite)"));
}

TEST_F(ReportFiguresTest, ShiftChartsShowHoursBatteriesAndStates) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  write_report_figures(store, {}, out_dir());

  const auto orders = figure("shift_orders_per_hour_run7.svg");
  ASSERT_TRUE(orders.ok()) << orders.problem;
  EXPECT_TRUE(shows(*orders.root, "orders completed (orders/h)"));
  EXPECT_TRUE(shows(*orders.root, "time into the shift (h)"));

  const auto energy = figure("shift_energy_per_hour_run7.svg");
  ASSERT_TRUE(energy.ok()) << energy.problem;
  // The shift ends at 3700 s: two hours; both orders completed in the first.
  EXPECT_TRUE(shows(*energy.root, "0-1"));
  EXPECT_TRUE(shows(*energy.root, "1-2"));
  EXPECT_EQ(group(*energy.root, "bars").all("rect").size(), 2u);

  const auto battery = figure("shift_battery_run7.svg");
  ASSERT_TRUE(battery.ok()) << battery.problem;
  EXPECT_EQ(group(*battery.root, "series").all("polyline").size(), 3u);  // 2 AGVs and the mean
  EXPECT_EQ(group(*battery.root, "legend").texts(), (std::vector<std::string>{"AGV 1", "AGV 2", "fleet mean"}));
  EXPECT_TRUE(shows(*battery.root, "state of charge (%)"));

  const auto states = figure("shift_utilisation_run7.svg");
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
  const auto names = written(write_report_figures(store, filter, out_dir()));
  EXPECT_EQ(names, (std::set<std::string>{"fig5_energy_by_goods.svg", "fig6_route_map_run3.svg"}));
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
  EXPECT_EQ(names, (std::set<std::string>{"fig4_reward_convergence.svg", "fig4_greedy_tasks.svg",
                                          "fig5_energy_by_goods.svg"}));
  const auto fig4 = figure("fig4_reward_convergence.svg");
  ASSERT_TRUE(fig4.ok()) << fig4.problem;
  EXPECT_EQ(group(*fig4.root, "series").all("polyline").size(), 1u);
  EXPECT_TRUE(mentions(*fig4.root, "eps-maddpg \u03b5=0.05"));
}

TEST_F(ReportFiguresTest, FilterValuesAreDataNotSql) {
  ResultStore store((dir_ / "results.db").string());
  fill(store);
  ReportFilter filter;
  filter.policies = {"x' OR '1'='1"};
  EXPECT_TRUE(written(write_report_figures(store, filter, out_dir())).empty());
}

TEST_F(ReportFiguresTest, AnEmptyStoreWritesNothing) {
  ResultStore store((dir_ / "results.db").string());
  EXPECT_TRUE(written(write_report_figures(store, {}, out_dir())).empty());
}

}  // namespace
}  // namespace agvsim
