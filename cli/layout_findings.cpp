#include "layout_findings.hpp"

#include "agvsim/io/input_error.hpp"

#include <fmt/format.h>

#include <map>

namespace agvsim::cli {
namespace {

std::size_t line_of(const std::vector<std::size_t>& lines, std::size_t index) {
  return index < lines.size() ? lines[index] : 0;
}

}  // namespace

std::vector<Finding> trap_warnings(const Layout& layout, const LayoutSourceLines& source,
                                   const LayoutTrapConfig& config) {
  std::vector<Finding> warnings;
  for (auto& trap : find_layout_traps(layout, config)) {
    Finding f;
    f.kind = std::string(to_string(trap.kind));
    f.message = std::move(trap.message);
    if (trap.aisle != kNoAisle) {
      f.file = source.edges_file;
      f.line = line_of(source.aisle_line, trap.aisle);
    } else {
      f.file = source.nodes_file;
      f.line = line_of(source.node_line, trap.node);
    }
    warnings.push_back(std::move(f));
  }
  return warnings;
}

std::vector<Finding> task_plan_errors(const TaskPlanCheck& check, const TaskSource& tasks,
                                      const LayoutSourceLines& source) {
  std::vector<Finding> errors;
  for (const auto& problem : check.problems) {
    if (problem.task) {
      errors.push_back({tasks.file, line_of(tasks.lines, *problem.task), "", problem.message});
    } else {
      errors.push_back({source.nodes_file, 0, "", problem.message});
    }
  }
  return errors;
}

void print_warnings(const std::vector<Finding>& warnings, std::size_t listed_per_kind) {
  std::map<std::string, std::size_t> listed, unlisted;
  for (const auto& w : warnings) {
    if (listed[w.kind] >= listed_per_kind) {
      ++unlisted[w.kind];
      continue;
    }
    ++listed[w.kind];
    fmt::print("{}\n", format_diagnostic({w.file, w.line, fmt::format("warning: {} [{}]", w.message, w.kind)}));
  }
  // A 4-connected grid can hold thousands of one kind: the first ones show the pattern.
  for (const auto& [kind, count] : unlisted) {
    fmt::print("... and {} more {} warnings not listed\n", count, kind);
  }
}

void print_errors(const std::vector<Finding>& errors) {
  for (const auto& e : errors) fmt::print(stderr, "{}\n", format_diagnostic({e.file, e.line, e.message}));
}

std::string count_by_kind(const std::vector<Finding>& warnings) {
  std::map<std::string, std::size_t> counts;
  for (const auto& w : warnings) ++counts[w.kind];
  std::string text;
  for (const auto& [kind, count] : counts) text += fmt::format("{}{} {}", text.empty() ? "" : ", ", kind, count);
  return text;
}

}  // namespace agvsim::cli
