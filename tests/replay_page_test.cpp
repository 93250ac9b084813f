// The replay page without a browser: it is one self-contained file, its
// embedded JSON says what the run was (read back with SQLite's own JSON
// parser), ids from user files cannot end its script blocks, and the run is
// read from the store as it was written.
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/layout_map.hpp"
#include "agvsim/reports/replay_page.hpp"
#include "agvsim/reports/replay_run.hpp"
#include "support/shift_run.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim {
namespace {

namespace fs = std::filesystem;

const std::string kHostileId = "R</script><script>alert(\"x\")</script>'&<!--";

// Two parks, a junction and a rack whose id tries to break out of the page.
Layout hostile_layout() {
  Layout layout;
  layout.add_node({"P1", NodeKind::park, {0.0, 0.0}, {}});
  layout.add_node({"P2", NodeKind::park, {0.0, 3.0}, {}});
  layout.add_node({"A", NodeKind::waypoint, {3.0, 0.0}, {}});
  layout.add_node({kHostileId, NodeKind::rack, {6.0, 0.0}, {}});
  layout.add_aisle({0, 2, 3.0});
  layout.add_aisle({1, 2, std::sqrt(18.0)});
  layout.add_aisle({2, 3, 3.0});
  return layout;
}

// AGV 1 drives P1 -> A -> rack and loads there, waiting once for AGV 2.
ReplayRun small_run() {
  ReplayRun run;
  run.run_id = 7;
  run.policy = "dstar-lite";
  run.layout = "data/<hostile>";
  run.status = "completed";
  run.end_s = 20.0;
  run.makespan_s = 15.0;
  run.total_energy_j = 1500.0;
  run.agvs = {{1, "P1", 1000.0, 18.0}, {2, "P2", 500.0, std::nullopt}};
  run.tasks = {{"T\"1</script>", 1, 2.0, 15.0, 600.0}, {"T2", std::nullopt, std::nullopt, std::nullopt, 0.0}};
  run.events = {{0.0, "place", 1, "P1", "", 0.0},       {0.0, "place", 2, "P2", "", 0.0},
                {2.0, "depart", 1, "P1", "A", 0.0},     {5.0, "arrive", 1, "A", "", 0.0},
                {5.0, "wait_begin", 1, "A", kHostileId, 0.0}, {6.0, "wait_end", 1, "A", "", 0.0},
                {6.0, "depart", 1, "A", kHostileId, 0.0}, {9.0, "arrive", 1, kHostileId, "", 0.0},
                {9.0, "load_begin", 1, kHostileId, "", 0.0}, {12.0, "load_end", 1, kHostileId, "", 0.0}};
  run.conflicts = {{5.0, "vertex", 1, 2, kHostileId, 1.0}};
  return run;
}

// A scratch SQLite file, so that SQLite's JSON functions can check the page's data.
class JsonReader {
 public:
  JsonReader()
      : path_(fs::temp_directory_path() / ("agvsim-replay-json-" + std::to_string(::getpid()) + ".sqlite")),
        store_(path_.string()) {}
  ~JsonReader() {
    std::error_code ignored;
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path_.string() + suffix, ignored);
  }
  // json_extract(json, path) as text ("" for null).
  std::string at(const std::string& json, const std::string& path) const {
    return store_.query("SELECT json_extract(?1, ?2)", {json, path}).at(0).at(0);
  }
  std::string length(const std::string& json, const std::string& path) const {
    return store_.query("SELECT json_array_length(?1, ?2)", {json, path}).at(0).at(0);
  }
  bool valid(const std::string& json) const { return store_.query("SELECT json_valid(?1)", {json}).at(0).at(0) == "1"; }

 private:
  fs::path path_;
  ResultStore store_;
};

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t count = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++count;
  return count;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

TEST(ReplayPage, IsOneFileThatLoadsNothingFromTheNetwork) {
  const std::string page = lower(render_replay_page(small_run(), hostile_layout()));
  EXPECT_TRUE(page.starts_with("<!doctype html>"));
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find(" src="), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("@import"), std::string::npos);
  // The only URL is the SVG namespace name, which browsers never fetch.
  const std::regex url("https?://[^\"' )]*");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), url); it != std::sregex_iterator(); ++it) {
    EXPECT_EQ(it->str(), "http://www.w3.org/2000/svg");
  }
}

TEST(ReplayPage, InlinesTheMapThePlayerAndItsStyle) {
  const std::string page = render_replay_page(small_run(), hostile_layout());
  EXPECT_EQ(page.find("<?xml"), std::string::npos) << "an XML declaration has no place inside HTML";
  EXPECT_NE(page.find("<g id=\"nodes\""), std::string::npos);
  EXPECT_NE(page.find("<g id=\"replay-agvs\">"), std::string::npos);
  EXPECT_NE(page.find("window.agvsimReplay"), std::string::npos);
  EXPECT_NE(page.find(".agv-ring"), std::string::npos);
  EXPECT_EQ(page.find("<!--agvsim:"), std::string::npos) << "a template slot was left unfilled";
}

TEST(ReplayPage, HostileIdsCannotEndTheScriptBlocks) {
  const std::string page = render_replay_page(small_run(), hostile_layout());
  // Three scripts: the error catcher, the data and the player; nothing else opens or closes one.
  EXPECT_EQ(count_of(lower(page), "<script"), 3u);
  EXPECT_EQ(count_of(lower(page), "</script"), 3u);
  EXPECT_EQ(page.find("alert(\"x\")"), std::string::npos);
  // In the map the id is escaped text.
  EXPECT_NE(page.find("R&lt;/script&gt;&lt;script&gt;alert(&quot;x&quot;)"), std::string::npos);
}

TEST(ReplayPage, DataRoundTripsThroughAJsonParser) {
  const ReplayRun run = small_run();
  const std::string json = replay_page_data_json(render_replay_page(run, hostile_layout()));
  const JsonReader read;
  ASSERT_TRUE(read.valid(json)) << json;
  EXPECT_EQ(read.at(json, "$.run.run_id"), "7");
  EXPECT_EQ(read.at(json, "$.run.layout"), "data/<hostile>");
  EXPECT_EQ(read.length(json, "$.agvs"), "2");
  EXPECT_EQ(read.length(json, "$.events"), std::to_string(run.events.size()));
  EXPECT_EQ(read.length(json, "$.nodes"), "4");
  EXPECT_EQ(read.at(json, "$.nodes[3].id"), kHostileId);
  EXPECT_EQ(read.at(json, "$.tasks[0].id"), "T\"1</script>");
  EXPECT_EQ(read.at(json, "$.tasks[1].complete_s"), "");
  EXPECT_EQ(read.at(json, "$.agvs[1].finished_s"), "");
  // Event 6: AGV 1 departs node 2 (A) for node 3 (the rack) at 6 s.
  EXPECT_EQ(read.at(json, "$.kinds[" + read.at(json, "$.events[6][1]") + "]"), "depart");
  EXPECT_EQ(std::stod(read.at(json, "$.events[6][0]")), 6.0);
  EXPECT_EQ(read.at(json, "$.events[6][2]"), "1");
  EXPECT_EQ(read.at(json, "$.events[6][3]"), "2");
  EXPECT_EQ(read.at(json, "$.events[6][4]"), "3");
  EXPECT_EQ(read.at(json, "$.events[0][4]"), "-1") << "no target node is -1";
  EXPECT_EQ(read.at(json, "$.conflicts[0].node"), "3");
  EXPECT_EQ(read.at(json, "$.conflicts[0].kind"), "vertex");
}

TEST(ReplayPage, AgvPositionsUseTheMapsOwnCoordinates) {
  const Layout layout = hostile_layout();
  const std::string page = render_replay_page(small_run(), layout);
  const std::string json = replay_page_data_json(page);
  // The node circles of the inlined map, in node order.
  const auto group = page.find("<g id=\"nodes\"");
  const std::string nodes = page.substr(group, page.find("</g>", group) - group);
  const std::regex circle("<circle cx=\"([-0-9.]+)\" cy=\"([-0-9.]+)\"");
  std::vector<std::pair<double, double>> drawn;
  for (auto it = std::sregex_iterator(nodes.begin(), nodes.end(), circle); it != std::sregex_iterator(); ++it) {
    drawn.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  ASSERT_EQ(drawn.size(), layout.node_count());
  const JsonReader read;
  for (std::size_t n = 0; n < drawn.size(); ++n) {
    const std::string node = "$.nodes[" + std::to_string(n) + "]";
    EXPECT_NEAR(std::stod(read.at(json, node + ".x_px")), drawn[n].first, 0.01) << n;
    EXPECT_NEAR(std::stod(read.at(json, node + ".y_px")), drawn[n].second, 0.01) << n;
  }
}

TEST(ReplayPage, ARunOfAnotherLayoutIsRefusedWithTheWayOut) {
  ReplayRun run = small_run();
  run.events.push_back({13.0, "depart", 1, "NOT-HERE", "A", 0.0});
  try {
    render_replay_page(run, hostile_layout());
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'NOT-HERE'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--layout"), std::string::npos) << e.what();
  }
}

TEST(ProratedEnergy, SpreadsEachTaskOverItsServiceAndTheRestOverTheAgvsWorkingTime) {
  const auto spans = prorated_energy(small_run());
  ASSERT_EQ(spans.size(), 3u);
  // AGV 1: its task from dispatch (2 s) to completion (15 s), the other 400 J over 0..18 s.
  EXPECT_EQ(spans[0].from_s, 2.0);
  EXPECT_EQ(spans[0].to_s, 15.0);
  EXPECT_EQ(spans[0].joules, 600.0);
  EXPECT_EQ(spans[1].from_s, 0.0);
  EXPECT_EQ(spans[1].to_s, 18.0);
  EXPECT_EQ(spans[1].joules, 400.0);
  // AGV 2 never parked: its energy runs to the end of the run.
  EXPECT_EQ(spans[2].to_s, 20.0);
  EXPECT_EQ(spans[2].joules, 500.0);
  double total_j = 0.0;
  for (const auto& s : spans) total_j += s.joules;
  EXPECT_EQ(total_j, small_run().total_energy_j);
}

class ReplayStore : public ::testing::Test {
 protected:
  ReplayStore()
      : path_(fs::temp_directory_path() / ("agvsim-replay-store-" + std::to_string(::getpid()) + ".sqlite")) {
    fs::remove(path_);
  }
  ~ReplayStore() override {
    std::error_code ignored;
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path_.string() + suffix, ignored);
  }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

TEST_F(ReplayStore, ReadsTheTraceTasksAgvsAndConflictsOfARun) {
  ResultStore store(path());
  RunResult result = test::one_hour_shift();
  result.conflicts = {{12.0, ConflictKind::vertex, 0, 1, test::kA, kNoAisle, 2.5}};
  const std::vector<TraceEvent> events = {{0.0, TraceKind::place, 0, test::kP1},
                                          {1.0, TraceKind::depart, 0, test::kP1, test::kA, 0},
                                          {3.0, TraceKind::arrive, 0, test::kA}};
  const auto run_id =
      store.write_run(test::shift_info(), result, test::shift_layout(), test::four_orders(), &events);
  const ReplayRun run = read_replay_run(store, run_id);
  EXPECT_EQ(run.policy, "dstar-lite");
  EXPECT_EQ(run.layout, "data/shift/layout");
  EXPECT_EQ(run.end_s, 3700.0);
  ASSERT_EQ(run.events.size(), 3u);
  EXPECT_EQ(run.events[1].kind, "depart");
  EXPECT_EQ(run.events[1].agv, 1u);
  EXPECT_EQ(run.events[1].node, "P1");
  EXPECT_EQ(run.events[1].to_node, "A");
  EXPECT_EQ(run.events[2].to_node, "");
  ASSERT_EQ(run.agvs.size(), 2u);
  EXPECT_EQ(run.agvs[1].home_node, "P2");
  ASSERT_EQ(run.tasks.size(), 4u);
  EXPECT_EQ(run.tasks[0].id, "O1");
  EXPECT_EQ(run.tasks[0].complete_s, 80.0);
  EXPECT_FALSE(run.tasks[2].agv.has_value()) << "O3 was refused, never dispatched";
  ASSERT_EQ(run.conflicts.size(), 1u);
  EXPECT_EQ(run.conflicts[0].node, "A");
  EXPECT_EQ(run.conflicts[0].blocker, 2u);
}

TEST_F(ReplayStore, ARunWithoutItsTraceSaysToRerunWithTrace) {
  ResultStore store(path());
  const auto run_id = test::write_shift(store);
  try {
    read_replay_run(store, run_id);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--trace"), std::string::npos) << e.what();
  }
}

TEST_F(ReplayStore, AMissingRunIsNamedWithTheRunsThereAre) {
  ResultStore store(path());
  test::write_shift(store);
  try {
    read_replay_run(store, 99);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no run 99 (its runs are 1..1)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace agvsim
