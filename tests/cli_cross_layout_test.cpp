// The new-user walk through `agvsim` on a layout centred on the
// origin (tests/data/io/cross): it validates, renders a whole and valid map,
// and every classical policy finishes its tasks (simulate runs the trace
// checker); a tasks file naming AGVs 1-6 for 12 tasks needs 6 park spots, not
// 12; spreadsheet files and absurd coordinates are refused in one line each.
#include "support/cli_runner.hpp"
#include "support/figure_store.hpp"
#include "support/xml_check.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

namespace agvsim::testing {
namespace {

const std::string kCross = std::string(AGVSIM_TEST_DATA_DIR) + "/io/cross";

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

class CrossLayoutCli : public CliTest {
 protected:
  // The cross with nodes.csv replaced.
  std::string cross_with_nodes(const std::string& nodes) const {
    const auto folder = scratch() / "cross";
    std::filesystem::create_directories(folder);
    for (const char* name : {"edges.csv", "obstacles.csv"}) {
      std::filesystem::copy_file(kCross + "/" + name, folder / name);
    }
    std::ofstream(folder / "nodes.csv", std::ios::binary) << nodes;
    return folder.string();
  }
};

TEST_F(CrossLayoutCli, Validates) {
  const auto run = agvsim("layout validate " + quoted(kCross) + " --tasks " + quoted(kCross + "/tasks.csv"));
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("outline: 18 x 18 m (bounding box)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\nvalid\n"), std::string::npos) << run.out;
  EXPECT_EQ(run.err, "");
}

TEST_F(CrossLayoutCli, RendersAWholeValidMap) {
  const auto map = path("cross.svg");
  const auto run = agvsim("layout render " + quoted(kCross) + " -o " + quoted(map) + " --tasks " +
                          quoted(kCross + "/tasks.csv"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto xml = test::parse_xml(read_text(map));
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_GT(test::expect_inside_view_box(*xml.root), 50u);
  EXPECT_TRUE(test::shows(*xml.root, "DW"));  // the door at (-8, 0)
  EXPECT_TRUE(test::shows(*xml.root, "RS"));  // the rack at (0, -8)
}

TEST_F(CrossLayoutCli, EveryClassicalPolicyFinishesItsTasks) {
  for (const char* policy : {"shortest", "dstar-lite", "reserve"}) {
    const auto run = agvsim("simulate --layout " + quoted(kCross) + " --tasks " + quoted(kCross + "/tasks.csv") +
                            " --policy " + policy);
    EXPECT_EQ(run.exit_code, 0) << policy << "\n" << run.out << run.err;
    EXPECT_NE(run.out.find("tasks done       4 / 4"), std::string::npos) << policy << "\n" << run.out;
    EXPECT_NE(run.out.find("no collisions"), std::string::npos) << policy << "\n" << run.out;
  }
}

TEST_F(CrossLayoutCli, TwelveTasksOnAgvsOneToSixRunOnSixParkSpots) {
  const std::string tasks = quoted(kCross + "/tasks_on_6_agvs.csv");
  const auto validate = agvsim("layout validate " + quoted(kCross) + " --tasks " + tasks);
  EXPECT_EQ(validate.exit_code, 0) << validate.out << validate.err;
  EXPECT_NE(validate.out.find("fleet: 6 AGVs"), std::string::npos) << validate.out;
  for (const char* policy : {"shortest", "dstar-lite", "reserve"}) {
    const auto run = agvsim("simulate --layout " + quoted(kCross) + " --tasks " + tasks + " --policy " + policy);
    EXPECT_EQ(run.exit_code, 0) << policy << "\n" << run.out << run.err;
    EXPECT_NE(run.out.find("tasks done       12 / 12"), std::string::npos) << policy << "\n" << run.out;
  }
}

TEST_F(CrossLayoutCli, TheReplayPutsEveryNodeInsideItsMap) {
  const auto db = path("runs.sqlite");
  const auto run = agvsim("simulate --layout " + quoted(kCross) + " --tasks " + quoted(kCross + "/tasks.csv") +
                          " --trace --db " + quoted(db));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const auto replay = agvsim("replay --db " + quoted(db) + " --run 1 -o " + quoted(path("run.html")) + " --layout " +
                             quoted(kCross));
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const std::string page = read_text(path("run.html"));
  // The map is the picture holding the player's layer (the page has icons too).
  const auto svg_at = page.rfind("<svg ", page.find("id=\"replay-overlay\""));
  ASSERT_NE(svg_at, std::string::npos);
  const auto number_after = [&](const std::string& key, std::size_t from) {
    return std::stod(page.substr(page.find(key, from) + key.size()));
  };
  const double width = number_after("width=\"", svg_at), height = number_after("height=\"", svg_at);
  std::size_t nodes = 0;
  for (auto at = page.find("\"x_px\":"); at != std::string::npos; at = page.find("\"x_px\":", at + 1)) {
    const double x = number_after("\"x_px\":", at), y = number_after("\"y_px\":", at);
    EXPECT_GT(x, 0.0);
    EXPECT_GT(y, 0.0);
    EXPECT_LT(x, width);
    EXPECT_LT(y, height);
    ++nodes;
  }
  EXPECT_EQ(nodes, 15u);
}

TEST_F(CrossLayoutCli, AnAbsurdCoordinateIsOneLineAtItsPlaceAndQuick) {
  const auto folder = cross_with_nodes(read_text(kCross + "/nodes.csv") + "FAR,waypoint,1e200,0,\n");
  const auto started = std::chrono::steady_clock::now();
  const auto render = agvsim("layout render " + quoted(folder) + " -o " + quoted(path("far.svg")));
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(10));
  EXPECT_EQ(render.exit_code, 1);
  EXPECT_EQ(line_count(render.err), 1u) << render.err;
  EXPECT_NE(render.err.find("nodes.csv:17: x_m 1e+200 is farther than 1e+06 m"), std::string::npos) << render.err;
  EXPECT_FALSE(std::filesystem::exists(path("far.svg")));
}

TEST_F(CrossLayoutCli, ASemicolonSeparatedNodesFileIsOneLineForItAndOneForTheEdges) {
  std::string nodes = read_text(kCross + "/nodes.csv");
  std::replace(nodes.begin(), nodes.end(), ',', ';');
  const auto run = agvsim("layout validate " + quoted(cross_with_nodes(nodes)));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(line_count(run.err), 2u) << run.err;
  EXPECT_NE(run.err.find("nodes.csv:1: the file is separated by ';'"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("edges.csv:1: from and to"), std::string::npos) << run.err;
}

TEST_F(CrossLayoutCli, AHeaderTypoIsTwoLinesNotFifteen) {
  std::string nodes = read_text(kCross + "/nodes.csv");
  nodes.replace(nodes.find("x_m"), 3, "x");
  const auto run = agvsim("layout validate " + quoted(cross_with_nodes(nodes)));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(line_count(run.err), 2u) << run.err;
  EXPECT_NE(run.err.find("unknown column 'x': did you mean 'x_m'?"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace agvsim::testing
