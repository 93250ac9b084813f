// `agvsim layout generate`: a grid warehouse for a fleet, written as a layout
// folder that `layout validate` accepts and that holds the fleet.
#include "support/cli_runner.hpp"

#include "agvsim/graph/connectivity.hpp"
#include "agvsim/io/layout_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

namespace agvsim::testing {
namespace {

class LayoutGenerateCli : public CliTest {};

TEST_F(LayoutGenerateCli, WritesAValidLayoutFolderWithAParkSpotPerAgv) {
  const auto folder = path("grid100");
  const auto run = agvsim("layout generate --agvs 100 -o " + quoted(folder));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("grid warehouse for 100 AGVs"), std::string::npos) << run.out;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(folder) / "nodes.csv"));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(folder) / "edges.csv"));

  const auto layout = load_layout(folder);
  EXPECT_GE(layout.nodes_of_kind(NodeKind::park).size(), 100u);
  EXPECT_EQ(strong_component_count(layout), 1u);
  const auto validated = agvsim("layout validate " + quoted(folder));
  EXPECT_EQ(validated.exit_code, 0) << validated.out << validated.err;
  EXPECT_NE(validated.out.find("valid"), std::string::npos);
}

TEST_F(LayoutGenerateCli, PrintsTheRateItIsSizedForAndKeepsTheCompactStyle) {
  const auto run = agvsim("layout generate --agvs 100 -o " + quoted(path("sized")));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("sized for 100 AGVs, about 438 orders/h"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("doors 3 south + 3 north"), std::string::npos) << run.out;
  const auto compact = agvsim("layout generate --agvs 100 --style compact -o " + quoted(path("compact")));
  ASSERT_EQ(compact.exit_code, 0) << compact.out << compact.err;
  EXPECT_EQ(compact.out.find("sized for"), std::string::npos) << compact.out;
  EXPECT_NE(compact.out.find("20 doors"), std::string::npos) << compact.out;  // as before issue 19
  EXPECT_EQ(agvsim("layout generate --agvs 10 --style tidal -o " + quoted(path("none"))).exit_code, 2);
}

// From 300 AGVs on, doors also line door bands inside the rack area: the
// summary counts them, and its doors are the layout's door nodes.
TEST_F(LayoutGenerateCli, CountsTheDoorsOfTheDoorBandsInItsSummary) {
  const std::string folder = path("banded");
  const auto run = agvsim("layout generate --agvs 300 -o " + quoted(folder));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  std::smatch total, split;
  ASSERT_TRUE(std::regex_search(run.out, total, std::regex("parks, ([0-9]+) doors,"))) << run.out;
  ASSERT_TRUE(std::regex_search(run.out, split,
                                std::regex("doors ([0-9]+) south \\+ ([0-9]+) north \\+ ([0-9]+) in ([0-9]+) door band")))
      << run.out;
  const int doors = std::stoi(total[1]);
  EXPECT_EQ(std::stoi(split[1]) + std::stoi(split[2]) + std::stoi(split[3]), doors);
  EXPECT_GE(std::stoi(split[4]), 1);
  EXPECT_EQ(load_layout(folder).nodes_of_kind(NodeKind::door).size(), static_cast<std::size_t>(doors));
}

TEST_F(LayoutGenerateCli, RefusesAnEmptyFleetOrAMissingOutput) {
  EXPECT_EQ(agvsim("layout generate --agvs 0 -o " + quoted(path("none"))).exit_code, 2);
  EXPECT_EQ(agvsim("layout generate --agvs 10").exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(path("none")));
}

}  // namespace
}  // namespace agvsim::testing
