// What `agvsim layout validate` finds beyond the summary, each at the file and
// line it is about: trap warnings (layout_traps.hpp) at their nodes.csv or
// edges.csv row, and what the simulation would refuse for the tasks and
// fleet (task_plan_check.hpp) at the tasks.csv row.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/core/task_plan_check.hpp"
#include "agvsim/graph/layout_traps.hpp"
#include "agvsim/io/layout_io.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace agvsim::cli {

struct Finding {
  std::string file;
  std::size_t line = 0;  // 0: the file as a whole
  std::string kind;      // a trap kind ("dead-end-bay"); empty for errors
  std::string message;
};

// The traps of the layout, as warnings at their source lines.
std::vector<Finding> trap_warnings(const Layout& layout, const LayoutSourceLines& source,
                                   const LayoutTrapConfig& config = {});

// A task list and where it was read from.
struct TaskSource {
  std::string file;
  std::vector<Task> tasks;
  std::vector<std::size_t> lines;  // [task index], 1-based
};

// The simulation's refusals (check_task_plan) as errors: at the task's line,
// or at the layout's nodes file for the fleet as a whole (too few park spots).
std::vector<Finding> task_plan_errors(const TaskPlanCheck& check, const TaskSource& tasks,
                                      const LayoutSourceLines& source);

// Prints the warnings on stdout, `file:line: warning: message [kind]`, the
// first `listed_per_kind` of each kind and then how many more there are.
void print_warnings(const std::vector<Finding>& warnings, std::size_t listed_per_kind);
// Prints the errors on stderr, `file:line: message`.
void print_errors(const std::vector<Finding>& errors);
// "dead-end-bay 1, narrow-run 2": the warnings by kind.
std::string count_by_kind(const std::vector<Finding>& warnings);

}  // namespace agvsim::cli
