// The replay of a gridlocked run (issue 14): the stuck AGVs are drawn as
// blocked, never grey "idle"; "Waiting" counts them; the episode is on the
// page (banner, bars under the slider, rings on its AGVs). The page data and
// the store are checked without a browser; the drawing in headless Chromium
// (skipped when it is not installed).
#include "support/cli_runner.hpp"
#include "support/shift_run.hpp"

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/replay_page.hpp"
#include "agvsim/reports/replay_run.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>

namespace agvsim {
namespace {

namespace fs = std::filesystem;
using agvsim::testing::quoted;
using agvsim::testing::read_text;

// P1, P2 (parks) - A, B (waypoints), A - B.
Layout two_lanes() {
  Layout layout;
  layout.add_node({"P1", NodeKind::park, {0.0, 0.0}, {}});
  layout.add_node({"P2", NodeKind::park, {4.0, 0.0}, {}});
  layout.add_node({"A", NodeKind::waypoint, {0.0, 2.0}, {}});
  layout.add_node({"B", NodeKind::waypoint, {4.0, 2.0}, {}});
  layout.add_aisle({0, 2, 2.0});
  layout.add_aisle({1, 3, 2.0});
  layout.add_aisle({2, 3, 4.0});
  return layout;
}

// From 3 s on AGV 1 halts again and again at A (its policy sees no way) and
// AGV 2 waits at B for A: a gridlock the watchdog found at 13 s, never freed.
ReplayRun stuck_run() {
  ReplayRun run;
  run.run_id = 3;
  run.policy = "dstar-lite";
  run.status = "gridlock";
  run.end_s = 40.0;
  run.agvs = {{1, "P1", 500.0, std::nullopt}, {2, "P2", 400.0, std::nullopt}};
  run.tasks = {{"T1", 1, 0.5, std::nullopt, 300.0}, {"T2", 2, 0.5, std::nullopt, 200.0}};
  run.events = {{0.0, "place", 1, "P1", "", 0.0},   {0.0, "place", 2, "P2", "", 0.0},
                {0.5, "dispatch", 1, "P1", "B", 0.0}, {0.5, "dispatch", 2, "P2", "A", 1.0},
                {1.0, "depart", 1, "P1", "A", 0.0},  {1.0, "depart", 2, "P2", "B", 0.0},
                {3.0, "arrive", 1, "A", "", 0.0},    {3.0, "arrive", 2, "B", "", 0.0},
                {3.0, "wait_begin", 2, "B", "A", 0.0}};
  for (double t = 3.0; t <= 20.0; t += 2.0) run.events.push_back({t, "halt", 1, "A", "", 2.0});
  run.gridlocks = {{13.0, 3.0, std::nullopt, 2, {1, 2}, {"A", "B"}}};
  return run;
}

TEST(ReplayGridlock, ThePageDataNamesTheEpisodeItsAgvsAndTheirNodes) {
  const std::string json = replay_page_data_json(render_replay_page(stuck_run(), two_lanes()));
  // Node indexes, as the page's events carry them: A is 2, B is 3.
  EXPECT_NE(json.find("\"gridlocks\":[{\"time_s\":13,\"since_s\":3,\"freed_s\":null,\"orders_affected\":2,"
                      "\"agvs\":[1,2],\"nodes\":[2,3]}]"),
            std::string::npos)
      << json.substr(json.find("\"gridlocks\""));
}

TEST(ReplayGridlock, ARunWithoutGridlocksHasAnEmptyList) {
  ReplayRun run = stuck_run();
  run.gridlocks.clear();
  EXPECT_NE(replay_page_data_json(render_replay_page(run, two_lanes())).find("\"gridlocks\":[]"), std::string::npos);
}

TEST(ReplayGridlock, TheStoredEpisodesAreReadWithTheirAgvsAndNodes) {
  const fs::path path = fs::temp_directory_path() / ("agvsim-replay-gridlock-" + std::to_string(::getpid()) + ".db");
  fs::remove(path);
  {
    ResultStore store(path.string());
    RunResult result = test::one_hour_shift();
    result.status = RunStatus::gridlock;
    result.gridlocks = {{1500.0, 900.0, {0, 1}, {test::kA, test::kR1}, 2, 1600.0},
                        {3000.0, 2400.0, {1}, {test::kD1}, 1, std::nullopt}};
    const std::vector<TraceEvent> events = {{0.0, TraceKind::place, 0, test::kP1}};
    const auto id = store.write_run(test::shift_info(), result, test::shift_layout(), test::four_orders(), &events);
    const ReplayRun run = read_replay_run(store, id);
    ASSERT_EQ(run.gridlocks.size(), 2u);
    EXPECT_EQ(run.gridlocks[0].since_s, 900.0);
    EXPECT_EQ(run.gridlocks[0].freed_s, 1600.0);
    EXPECT_EQ(run.gridlocks[0].agvs, (std::vector<std::size_t>{1, 2}));
    EXPECT_EQ(run.gridlocks[0].nodes, (std::vector<std::string>{"A", "R1"}));
    EXPECT_FALSE(run.gridlocks[1].freed_s.has_value());
    EXPECT_EQ(run.gridlocks[1].orders_affected, 1u);
  }
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path.string() + suffix, ignored);
}

std::optional<fs::path> find_chromium() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream folders(path);
  for (std::string folder; std::getline(folders, folder, ':');) {
    for (const char* name : {"chromium", "chromium-browser"}) {
      const fs::path candidate = fs::path(folder) / name;
      std::error_code ignored;
      if (fs::is_regular_file(candidate, ignored)) return candidate;
    }
  }
  return std::nullopt;
}

std::string body_attribute(const std::string& dom, const std::string& name) {
  const auto begin = dom.find("<body");
  if (begin == std::string::npos) return "";
  const std::string body = dom.substr(begin, dom.find('>', begin) - begin);
  std::smatch match;
  return std::regex_search(body, match, std::regex(" data-" + name + "=\"([^\"]*)\"")) ? match[1].str() : "";
}

// The class of AGV `agv`'s marker ("agv state-halted gridlocked").
std::string marker_class(const std::string& dom, int agv) {
  std::smatch match;
  const std::regex marker("<g class=\"([^\"]*)\" data-agv=\"" + std::to_string(agv) + "\"");
  return std::regex_search(dom, match, marker) ? match[1].str() : "";
}

class ReplayGridlockInBrowser : public agvsim::testing::CliTest {
 protected:
  void SetUp() override {
    chromium_ = find_chromium();
    if (!chromium_) GTEST_SKIP() << "chromium is not installed (bash .ci/install-deps installs it)";
    std::ofstream(path("run.html"), std::ios::binary) << render_replay_page(stuck_run(), two_lanes());
  }

  // The page paused at `time_s`, as headless Chromium leaves its DOM.
  std::string dom_at(double time_s) const {
    const std::string url = "file://" + path("run.html") + "#t=" + std::to_string(time_s);
    const std::string command = quoted(chromium_->string()) +
                                " --headless=new --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run"
                                " --user-data-dir=" + quoted(path("profile")) +
                                " --virtual-time-budget=2000 --dump-dom " + quoted(url) + " >" +
                                quoted(path("dom.html")) + " 2>" + quoted(path("chromium.err"));
    EXPECT_EQ(std::system(command.c_str()), 0) << read_text(path("chromium.err"));
    return read_text(path("dom.html"));
  }

  std::optional<fs::path> chromium_;
};

TEST_F(ReplayGridlockInBrowser, StuckAgvsAreDrawnBlockedAndCountedAsWaitingNeverIdle) {
  // 30 s: ten seconds after AGV 1's last halt began and eight after it "ended";
  // the page used to turn it grey, "idle", and show "Waiting 0" for a halt.
  const std::string dom = dom_at(30.0);
  ASSERT_EQ(body_attribute(dom, "replay-errors"), "0") << dom.substr(0, 3000);
  EXPECT_EQ(marker_class(dom, 1), "agv state-halted gridlocked");
  EXPECT_EQ(marker_class(dom, 2), "agv state-waiting gridlocked");
  EXPECT_EQ(body_attribute(dom, "replay-waiting"), "2");
  EXPECT_NE(dom.find("<dd id=\"total-waiting\">2</dd>"), std::string::npos);
  // The banner names the episode; the bars under the slider are shown.
  EXPECT_EQ(body_attribute(dom, "replay-gridlock"), "1");
  EXPECT_EQ(body_attribute(dom, "replay-gridlocked-agvs"), "2");
  EXPECT_NE(dom.find("Gridlock: no task advanced since 3.0 s (watchdog at 13.0 s); AGV 1 at A, AGV 2 at B; "
                     "2 orders affected; never freed"),
            std::string::npos);
  EXPECT_NE(dom.find("class=\"gridlock-bar\""), std::string::npos);
}

TEST_F(ReplayGridlockInBrowser, BeforeTheEpisodeNothingIsMarked) {
  const std::string dom = dom_at(2.0);  // both AGVs on their way
  ASSERT_EQ(body_attribute(dom, "replay-errors"), "0");
  EXPECT_EQ(marker_class(dom, 1), "agv state-transit");
  EXPECT_EQ(body_attribute(dom, "replay-gridlock"), "0");
  EXPECT_EQ(body_attribute(dom, "replay-waiting"), "0");
  EXPECT_NE(dom.find("id=\"replay-gridlock\" role=\"status\" hidden"), std::string::npos);
}

}  // namespace
}  // namespace agvsim
