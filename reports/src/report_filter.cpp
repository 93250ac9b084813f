// The report filter as SQL (report_filter.hpp): the query text gets one `?`
// per value, never the value.
#include "agvsim/reports/report_filter.hpp"

#include <fmt/format.h>

namespace agvsim {
namespace {

// "(?, ?, ?)" for n values.
std::string placeholders(std::size_t n) {
  std::string text = "(";
  for (std::size_t i = 0; i < n; ++i) text += i == 0 ? "?" : ", ?";
  return text + ")";
}

void add(RunCondition& c, const std::string& condition, const std::vector<std::string>& values) {
  c.sql += " AND " + condition;
  c.params.insert(c.params.end(), values.begin(), values.end());
}

}  // namespace

std::string scenario_condition(std::size_t count, const std::string& prefix) {
  const std::string list = placeholders(count);
  return fmt::format("({0}scenario IN {1} OR substr({0}scenario_key, 1, 8) IN {1} OR {0}scenario_key IN {1})", prefix,
                     list);
}

RunCondition run_condition(const ReportFilter& filter, std::string_view prefix) {
  RunCondition c;
  if (!filter.policies.empty()) {
    add(c, fmt::format("{}policy IN {}", prefix, placeholders(filter.policies.size())), filter.policies);
  }
  if (!filter.runs.empty()) {
    // Bound as text; SQLite compares them with the INTEGER run_id as numbers.
    std::vector<std::string> ids;
    for (const std::int64_t id : filter.runs) ids.push_back(fmt::format("{}", id));
    add(c, fmt::format("{}run_id IN {}", prefix, placeholders(ids.size())), ids);
  }
  if (!filter.scenarios.empty()) {
    std::vector<std::string> values;
    for (int k = 0; k < 3; ++k) values.insert(values.end(), filter.scenarios.begin(), filter.scenarios.end());
    add(c, scenario_condition(filter.scenarios.size(), std::string(prefix)), values);
  }
  return c;
}

}  // namespace agvsim
