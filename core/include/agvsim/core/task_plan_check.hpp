// What the Simulation constructor would refuse for a task list run with the
// fixed dispatcher (`agvsim simulate --tasks FILE [--agvs N]`), found before
// anything runs and tied to the task it is about, so `agvsim layout validate`
// can name the line. It follows the engine's own rules (simulation.hpp):
// the fleet (fleet_size_for unless given), the homes (home_nodes_for), the
// AGV of each task (its agv, else index % fleet), and every AGV's tasks in
// release order chained home -> load -> unload -> ... -> home along aisle
// directions, as energy_lower_bound_j chains them.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {

struct TaskPlanProblem {
  std::optional<std::size_t> task;  // index into the tasks; empty: the fleet or layout as a whole
  std::string message;              // names tasks, AGVs (1-based) and nodes by id
};

struct TaskPlanCheck {
  std::size_t fleet = 0;              // the fleet the engine would run
  std::vector<NodeIndex> homes;       // AGV i's home; empty when the homes cannot be chosen
  std::vector<TaskPlanProblem> problems;  // in task order, fleet-wide ones first
};

// agv_count 0: the engine's default (one AGV per task, or as many as the
// highest agv column). Problems: an agv beyond the fleet, a fleet larger than
// the park spots (pinned on the first task needing an AGV without a spot), on
// a layout without park spots an AGV without a task or two AGVs starting on
// one node, a task no route of its AGV reaches, an AGV that cannot get home.
// start_nodes, when given, are the homes (SimulationConfig::start_nodes, as a
// MovingAI run's .scen start cells): parks are then not homes, and the nodes
// are checked as the engine checks them (one per AGV, distinct).
TaskPlanCheck check_task_plan(const Layout& layout, const std::vector<Task>& tasks, std::size_t agv_count = 0,
                              const std::vector<NodeIndex>& start_nodes = {});

}  // namespace agvsim
