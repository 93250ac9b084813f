// Which runs a report covers: the user's --policy, --run and --scenario
// choices. Every filter goes into SQL as a bound parameter, never pasted
// into query text.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

struct ReportFilter {
  std::vector<std::string> policies;  // empty: every policy
  std::vector<std::int64_t> runs;     // empty: every run
  // Scenario names (runs.scenario) or fingerprints, whole or their first 8
  // digits as the report shows them; empty: every scenario.
  std::vector<std::string> scenarios;
  // Layouts as the runs were given them (runs.layout) or their last path
  // parts ("paper", "data/paper"); empty: every layout.
  std::vector<std::string> layouts;
};

// The one way a report turns the filter into SQL: a condition ("1" for no
// filter, else its parts joined by AND) with one `?` per value, and the
// values of those `?` in order.
struct SqlFilter {
  std::string sql = "1";
  std::vector<std::string> params;
};
// On `runs` columns qualified by `prefix` ("" or "r.").
SqlFilter run_filter(const ReportFilter& filter, std::string_view prefix);
// On a training run: its policy column, with a run filter the training
// runs of the selected evaluation runs (run_params key training_run), with
// a layout filter the training runs on those layouts.
SqlFilter training_filter(const ReportFilter& filter, std::string_view policy_column,
                          std::string_view training_id_column);

}  // namespace agvsim
