// From `agvsim experiment --db` to the report's pictures: the first seed of
// each policy keeps its trace, so the report asked for per-run figures draws
// a route map per policy next to the paper's Figure 5.
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/figures.hpp"

#include "support/cli_runner.hpp"
#include "support/xml_check.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

namespace agvsim {
namespace {

using ReportExperimentTest = testing::CliTest;

TEST_F(ReportExperimentTest, TheFirstSeedOfEachPolicyIsTracedAndGetsARouteMap) {
  const auto db = (scratch() / "results.db").string();
  const auto run = agvsim("experiment --policies shortest,reserve --seeds 2 --db " + testing::quoted(db));
  ASSERT_EQ(run.exit_code, 0) << run.err;

  const ResultStore store(db);
  const auto traced = store.query(
      "SELECT r.policy, r.seed, EXISTS (SELECT 1 FROM events e WHERE e.run_id = r.run_id) FROM runs r "
      "ORDER BY r.run_id");
  ASSERT_EQ(traced.size(), 4u);
  for (const auto& row : traced) EXPECT_EQ(row[2], row[1] == "1" ? "1" : "0") << row[0] << " seed " << row[1];

  const auto out = scratch() / "figures";
  std::set<std::string> names;
  FigureOptions options;
  options.run_figures = true;
  for (const auto& path : write_report_figures(store, {}, out.string(), options)) {
    names.insert(std::filesystem::path(path).filename().string());
    const auto xml = test::parse_xml(testing::read_text(path));
    EXPECT_TRUE(xml.ok()) << path << ": " << xml.problem;
  }
  std::set<std::string> route_maps;
  for (const auto& name : names) {
    if (name.starts_with("fig6_")) route_maps.insert(name);
  }
  EXPECT_TRUE(names.contains("fig5_energy_by_goods.svg"));
  // The traced runs, seed 1 of each policy, named with policy and scenario.
  EXPECT_EQ(route_maps, (std::set<std::string>{"fig6_route_map_run1_shortest_paper-tasks.svg",
                                               "fig6_route_map_run2_reserve_paper-tasks.svg"}));
  EXPECT_TRUE(names.contains("gantt_run1_shortest_paper-tasks.svg"));
}

}  // namespace
}  // namespace agvsim
