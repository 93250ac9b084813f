// The store the report figure tests draw from: a small warehouse written
// as a layout folder, paper runs of several policies (the first of each
// traced, with conflicts, a deadlock and rack stock), two training runs and
// a shift; and a check that a figure draws nothing outside its viewBox.
#pragma once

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

namespace agvsim::test {

namespace fs = std::filesystem;

// The shift fixture's nodes moved 2 m north (W1 sat south of the origin),
// with aisles as long as the straight lines between them, so that
// load_layout accepts the folder written for the maps.
inline Layout map_layout() {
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
inline std::vector<Task> three_goods() {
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
inline RunResult paper_run(const std::vector<double>& energy_j) {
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
inline RunResult traced_run(const std::vector<double>& energy_j) {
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
inline std::vector<TraceEvent> trace() {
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

class FigureStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("agvsim_figures_" + std::string(info->test_suite_name()) + "_" + std::string(info->name()) + "_" +
            std::to_string(::getpid()));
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

  // The figures written with per-run figures on, by file name.
  std::set<std::string> write_all(const ResultStore& store, ReportFilter filter = {}) const {
    FigureOptions options;
    options.run_figures = true;
    return written(write_report_figures(store, filter, out_dir(), options));
  }

  XmlResult figure(const std::string& name) const {
    std::ifstream in(fs::path(out_dir()) / name);
    std::stringstream text;
    text << in.rdbuf();
    return parse_xml(text.str());
  }

  fs::path dir_;
};

inline bool shows(const XmlElement& root, const std::string& text) {
  const auto texts = root.texts();
  return std::find(texts.begin(), texts.end(), text) != texts.end();
}

inline bool mentions(const XmlElement& root, const std::string& part) {
  for (const auto& t : root.texts()) {
    if (t.find(part) != std::string::npos) return true;
  }
  return false;
}


// Every rect, circle and line, and every unrotated text (its width guessed
// at 0.6 em per character), lies inside the root's width x height: nothing
// is cut off. Returns how many elements were checked.
inline std::size_t expect_inside_view_box(const XmlElement& root) {
  const double width = std::stod(root.attribute("width"));
  const double height = std::stod(root.attribute("height"));
  EXPECT_EQ(root.attribute("viewBox"), "0 0 " + root.attribute("width") + " " + root.attribute("height"));
  constexpr double kSlack = 0.01;
  const auto inside = [&](double x0, double y0, double x1, double y1, const std::string& what) {
    EXPECT_GE(x0, -kSlack) << what;
    EXPECT_GE(y0, -kSlack) << what;
    EXPECT_LE(x1, width + kSlack) << what << " (width " << width << ")";
    EXPECT_LE(y1, height + kSlack) << what << " (height " << height << ")";
  };
  const auto num = [](const XmlElement* e, const char* key) { return std::stod(e->attribute(key)); };
  std::size_t checked = 0;
  for (const auto* r : root.all("rect")) {
    inside(num(r, "x"), num(r, "y"), num(r, "x") + num(r, "width"), num(r, "y") + num(r, "height"), "rect");
    ++checked;
  }
  for (const auto* c : root.all("circle")) {
    const double r = num(c, "r");
    inside(num(c, "cx") - r, num(c, "cy") - r, num(c, "cx") + r, num(c, "cy") + r, "circle");
    ++checked;
  }
  for (const auto* l : root.all("line")) {
    inside(std::min(num(l, "x1"), num(l, "x2")), std::min(num(l, "y1"), num(l, "y2")),
           std::max(num(l, "x1"), num(l, "x2")), std::max(num(l, "y1"), num(l, "y2")), "line");
    ++checked;
  }
  for (const auto* t : root.all("text")) {
    if (!t->attribute("transform").empty()) continue;  // rotated labels run along racks and axes
    std::size_t characters = 0;
    for (const char c : t->text) characters += (static_cast<unsigned char>(c) & 0xC0U) == 0x80U ? 0 : 1;
    const double font = num(t, "font-size");
    const double extent = 0.6 * font * static_cast<double>(characters);
    const std::string anchor = t->attribute("text-anchor");
    const double x = num(t, "x");
    const double left = anchor == "end" ? x - extent : anchor == "middle" ? x - extent / 2.0 : x;
    inside(left, num(t, "y") - font, left + extent, num(t, "y"), "text '" + t->text + "'");
    ++checked;
  }
  return checked;
}

}  // namespace agvsim::test
