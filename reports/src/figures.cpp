#include "agvsim/reports/figures.hpp"

#include "figure_parts.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace agvsim {
namespace figures {
namespace {

void append_in_list(SqlQuery& query, const std::string& column, const std::vector<std::string>& values) {
  query.sql += fmt::format(" AND {} IN (", column);
  for (std::size_t i = 0; i < values.size(); ++i) {
    query.sql += i == 0 ? "?" : ", ?";
    query.params.push_back(values[i]);
  }
  query.sql += ")";
}

std::vector<std::string> run_ids_as_text(const ReportFilter& filter) {
  std::vector<std::string> ids;
  for (const auto id : filter.runs) ids.push_back(fmt::format("{}", id));
  return ids;
}

}  // namespace

void append_run_filter(SqlQuery& query, const ReportFilter& filter, const std::string& runs_alias) {
  if (!filter.policies.empty()) append_in_list(query, runs_alias + ".policy", filter.policies);
  // Bound as text, the ids are compared as integers: run_id is INTEGER.
  if (!filter.runs.empty()) append_in_list(query, "CAST(" + runs_alias + ".run_id AS TEXT)", run_ids_as_text(filter));
  if (!filter.scenarios.empty()) {
    query.sql += " AND " + scenario_condition(filter.scenarios.size(), runs_alias + ".");
    for (int k = 0; k < 3; ++k) query.params.insert(query.params.end(), filter.scenarios.begin(), filter.scenarios.end());
  }
}

void append_training_filter(SqlQuery& query, const ReportFilter& filter, const std::string& training_alias) {
  if (!filter.policies.empty()) append_in_list(query, training_alias + ".policy", filter.policies);
  if (!filter.runs.empty()) {
    query.sql += fmt::format(
        " AND CAST({}.id AS TEXT) IN (SELECT p.value FROM run_params p WHERE p.key = 'training_run'", training_alias);
    append_in_list(query, "CAST(p.run_id AS TEXT)", run_ids_as_text(filter));
    query.sql += ")";
  }
}

double to_number(const std::string& text) {
  if (text.empty()) return std::numeric_limits<double>::quiet_NaN();
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size()) {
    throw std::runtime_error(fmt::format("report: '{}' in the store is not a number", text));
  }
  return value;
}

std::int64_t to_integer(const std::string& text) {
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc{} || end != text.data() + text.size()) {
    throw std::runtime_error(fmt::format("report: '{}' in the store is not an integer", text));
  }
  return value;
}

std::string policy_label(const std::string& policy, const std::string& epsilon) {
  if (policy == "eps-maddpg" && !epsilon.empty()) return fmt::format("{}({})", policy, epsilon);
  return policy;
}

}  // namespace figures

std::vector<std::string> write_report_figures(const ResultStore& store, const ReportFilter& filter,
                                              const std::string& out_dir) {
  const figures::FigureLimits limits;
  std::vector<figures::Figure> all;
  for (auto&& part : {figures::reward_convergence_figure(store, filter),
                      figures::greedy_evaluation_figure(store, filter), figures::energy_by_goods_figure(store, filter),
                      figures::route_map_figures(store, filter, limits),
                      figures::shift_figures(store, filter, limits)}) {
    all.insert(all.end(), part.begin(), part.end());
  }
  std::filesystem::create_directories(out_dir);
  std::vector<std::string> written;
  for (const auto& [name, svg] : all) {
    const std::string path = (std::filesystem::path(out_dir) / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << svg;
    out.close();
    if (!out) throw std::runtime_error(fmt::format("{}: could not write the figure", path));
    written.push_back(path);
  }
  return written;
}

}  // namespace agvsim
