// The refusals of a task no route serves, worded once: both lower bounds and
// check_tasks_reachable (which runs before a run in their place, the bounds
// coming at its end) must refuse the same tasks with the same words. Private
// to the core library.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace agvsim {

[[noreturn]] inline void refuse_unserved_order(const Task& task) {
  throw std::invalid_argument(fmt::format("task '{}' cannot be carried out: no route from {} to {}", task.id,
                                          task.load_name, task.unload_name));
}

[[noreturn]] inline void refuse_unserved_task(const Layout& layout, const Task& task, std::size_t agv,
                                              NodeIndex home) {
  throw std::invalid_argument(
      fmt::format("task '{}' cannot be carried out by AGV {}: no route from its park spot {} through {} to {}",
                  task.id, agv + 1, layout.node(home).id, task.load_name, task.unload_name));
}

[[noreturn]] inline void refuse_no_way_home(const Layout& layout, std::size_t agv, NodeIndex home) {
  throw std::invalid_argument(
      fmt::format("AGV {} cannot return to its park spot {} after its last task", agv + 1, layout.node(home).id));
}

// An order bound's total: each task's cheapest leg plus its service, summed
// in task order whatever search found the legs (so the last bits never
// depend on how the searches were grouped); an infinite leg is refused.
inline double sum_order_legs_j(const std::vector<Task>& tasks, const std::vector<double>& leg_j,
                               double service_j) {
  double total_j = 0.0;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (!std::isfinite(leg_j[t])) refuse_unserved_order(tasks[t]);
    total_j += leg_j[t] + service_j;
  }
  return total_j;
}

}  // namespace agvsim
