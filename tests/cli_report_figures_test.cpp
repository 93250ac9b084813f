// `agvsim report --out DIR`: the comparison figures by default, the figures
// of single runs only with --run-figures or for the runs --run names.
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

namespace agvsim {
namespace {

using testing::quoted;
using CliReportFiguresTest = testing::CliTest;

std::set<std::string> svg_files(const std::filesystem::path& folder) {
  std::set<std::string> names;
  if (!std::filesystem::exists(folder)) return names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".svg") names.insert(entry.path().filename().string());
  }
  return names;
}

TEST_F(CliReportFiguresTest, RunFiguresOnlyWithTheFlagOrForNamedRuns) {
  const std::string db = path("results.db");
  const auto traced = agvsim("simulate --policy shortest --trace --db " + quoted(db));
  ASSERT_EQ(traced.exit_code, 0) << traced.err;

  const auto plain = scratch() / "plain";
  ASSERT_EQ(agvsim("report --db " + quoted(db) + " --out " + quoted(plain.string())).exit_code, 0);
  for (const auto& name : svg_files(plain)) EXPECT_EQ(name.find("_run"), std::string::npos) << name;

  const auto all = scratch() / "all";
  const auto run = agvsim("report --db " + quoted(db) + " --out " + quoted(all.string()) + " --run-figures");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto names = svg_files(all);
  for (const auto* name : {"fig6_route_map_run1_shortest_paper-tasks.svg", "gantt_run1_shortest_paper-tasks.svg"}) {
    EXPECT_TRUE(names.contains(name)) << name;
    EXPECT_NE(run.out.find("wrote " + (all / name).string()), std::string::npos) << name;
  }

  const auto named = scratch() / "named";
  ASSERT_EQ(agvsim("report --db " + quoted(db) + " --out " + quoted(named.string()) + " --run 1").exit_code, 0);
  EXPECT_TRUE(svg_files(named).contains("fig6_route_map_run1_shortest_paper-tasks.svg"));
}

}  // namespace
}  // namespace agvsim
