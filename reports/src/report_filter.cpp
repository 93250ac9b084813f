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

void add(SqlFilter& c, const std::string& condition, const std::vector<std::string>& values) {
  c.sql += " AND " + condition;
  c.params.insert(c.params.end(), values.begin(), values.end());
}

std::string scenario_condition_text(std::size_t count, const std::string& prefix) {
  const std::string list = placeholders(count);
  return fmt::format("({0}scenario IN {1} OR substr({0}scenario_key, 1, 8) IN {1} OR {0}scenario_key IN {1})", prefix,
                     list);
}

std::vector<std::string> run_ids(const ReportFilter& filter) {
  std::vector<std::string> ids;
  for (const std::int64_t id : filter.runs) ids.push_back(fmt::format("{}", id));
  return ids;
}

}  // namespace

SqlFilter run_filter(const ReportFilter& filter, std::string_view prefix) {
  SqlFilter c;
  if (!filter.policies.empty()) {
    add(c, fmt::format("{}policy IN {}", prefix, placeholders(filter.policies.size())), filter.policies);
  }
  if (!filter.runs.empty()) {
    // Bound as text; SQLite compares them with the INTEGER run_id as numbers.
    add(c, fmt::format("{}run_id IN {}", prefix, placeholders(filter.runs.size())), run_ids(filter));
  }
  if (!filter.scenarios.empty()) {
    std::vector<std::string> values;
    for (int k = 0; k < 3; ++k) values.insert(values.end(), filter.scenarios.begin(), filter.scenarios.end());
    add(c, scenario_condition_text(filter.scenarios.size(), std::string(prefix)), values);
  }
  if (!filter.layouts.empty()) {
    // A layout matches as given or by its last path parts: "paper" selects
    // runs of "data/paper" and "/home/me/agvsim/data/paper".
    std::string any;
    std::vector<std::string> values;
    for (const std::string& layout : filter.layouts) {
      any += fmt::format("{}{}layout = ? OR {}layout LIKE '%/' || ?", any.empty() ? "" : " OR ", prefix, prefix);
      values.push_back(layout);
      values.push_back(layout);
    }
    add(c, "(" + any + ")", values);
  }
  return c;
}

SqlFilter training_filter(const ReportFilter& filter, std::string_view policy_column,
                          std::string_view training_id_column) {
  SqlFilter c;
  if (!filter.policies.empty()) {
    add(c, fmt::format("{} IN {}", policy_column, placeholders(filter.policies.size())), filter.policies);
  }
  if (!filter.runs.empty()) {
    add(c,
        fmt::format("{} IN (SELECT CAST(value AS INTEGER) FROM run_params WHERE key = 'training_run' AND "
                    "run_id IN {})",
                    training_id_column, placeholders(filter.runs.size())),
        run_ids(filter));
  }
  if (!filter.layouts.empty()) {
    std::string any;
    std::vector<std::string> values;
    for (const std::string& layout : filter.layouts) {
      any += fmt::format("{}layout = ? OR layout LIKE '%/' || ?", any.empty() ? "" : " OR ");
      values.push_back(layout);
      values.push_back(layout);
    }
    add(c, fmt::format("{} IN (SELECT id FROM training_runs WHERE {})", training_id_column, any), values);
  }
  return c;
}

}  // namespace agvsim
