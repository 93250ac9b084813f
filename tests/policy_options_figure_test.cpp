// The report figures keep runs of one planner under different options apart
// (run_params policy_options, runner/planner_options.hpp), labelled as the
// report views label them: eco and eco --time-weight 100 are two bars of
// Figure 5 and get route maps of their own, never one pooled series.
#include "support/figure_store.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace agvsim {
namespace {

using test::group;
using test::mentions;
using test::shows;

class EcoFigures : public test::FigureStoreTest {
 protected:
  // Runs 1-2 eco with its defaults, 3-4 eco(time_weight=100); the first of each traced.
  void fill_runs(ResultStore& store) const {
    const auto goods = test::three_goods();
    const auto layout = test::map_layout();
    const auto events = test::trace();
    for (const bool weighted : {false, true}) {
      for (const std::uint64_t seed : {1U, 2U}) {
        RunInfo info = paper_info("eco", seed);
        info.params.emplace_back("time_weight", weighted ? "100" : "0");
        if (weighted) info.params.emplace_back("policy_options", "time_weight=100");
        const double joules = weighted ? 2000.0 : 1000.0;
        if (seed == 1) {
          store.write_run(info, test::traced_run({joules, joules, joules}), layout, goods, &events);
        } else {
          store.write_run(info, test::paper_run({joules, joules, joules}), layout, goods);
        }
      }
    }
  }
};

TEST_F(EcoFigures, Figure5HasABarPerOptionSetLabelledAsTheViewsLabelIt) {
  ResultStore store((dir_ / "results.db").string());
  fill_runs(store);
  // The views' own label, for the comparison with the figure.
  EXPECT_EQ(store.query("SELECT DISTINCT policy FROM policy_comparison ORDER BY policy"),
            (std::vector<std::vector<std::string>>{{"eco"}, {"eco(time_weight=100)"}}));
  write_report_figures(store, {}, out_dir());
  const auto xml = figure("fig5_energy_by_goods.svg");
  ASSERT_TRUE(xml.ok()) << xml.problem;
  EXPECT_TRUE(shows(*xml.root, "eco"));
  EXPECT_TRUE(shows(*xml.root, "eco(time_weight=100)"));
  const auto bars = group(*xml.root, "bars").all("rect");
  ASSERT_EQ(bars.size(), 6U) << "2 option sets x 3 kinds of goods";
  // Delivered (first series): 1 kJ per task with the defaults, 2 kJ with the
  // time weight; pooled they would be one bar of 1.5 kJ.
  EXPECT_NEAR(std::stod(bars[1]->attribute("height")) / std::stod(bars[0]->attribute("height")), 2.0, 0.01);
  // Each pair of seeds agrees: no interval to draw, as for any one outcome.
  EXPECT_TRUE(group(*xml.root, "error-bars").all("line").empty());
}

TEST_F(EcoFigures, EachOptionSetGetsItsOwnPerRunFiguresNamedByItsLabel) {
  ResultStore store((dir_ / "results.db").string());
  fill_runs(store);
  const auto names = write_all(store);
  for (const std::string name :
       {"fig6_route_map_run1_eco_paper.svg", "fig6_route_map_run3_eco-time_weight-100_paper.svg",
        "gantt_run1_eco_paper.svg", "gantt_run3_eco-time_weight-100_paper.svg"}) {
    EXPECT_TRUE(names.contains(name)) << name;
  }
  EXPECT_FALSE(names.contains("fig6_route_map_run2_eco_paper.svg")) << "one run per label and scenario";
  const auto map = figure("fig6_route_map_run3_eco-time_weight-100_paper.svg");
  ASSERT_TRUE(map.ok()) << map.problem;
  EXPECT_TRUE(mentions(*map.root, "run 3 (eco(time_weight=100), paper)"));
}

}  // namespace
}  // namespace agvsim
