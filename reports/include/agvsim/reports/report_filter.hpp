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
};

// The SQL condition of `scenarios` on `runs` columns qualified by `prefix`
// ("" or "r."), with a `?` per value; values 3 times over, in order.
std::string scenario_condition(std::size_t count, const std::string& prefix);

// The whole filter as one SQL condition on `runs` columns qualified by
// `prefix` ("" or "r."): "1" for no filter, else its parts joined by AND,
// one `?` per value, and the values of those `?` in order.
struct RunCondition {
  std::string sql = "1";
  std::vector<std::string> params;
};
RunCondition run_condition(const ReportFilter& filter, std::string_view prefix);

}  // namespace agvsim
