// check_task_plan (task_plan_check.hpp): the engine's start-up refusals,
// replayed with reachability in place of energies (a leg costs a finite energy
// exactly when a route exists), each tied to its task.
#include "agvsim/core/task_plan_check.hpp"

#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/connectivity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <stdexcept>

namespace agvsim {
namespace {

std::string where_home(bool parks) { return parks ? "its park spot" : "its start node"; }

// Homes on a layout without park spots, as home_nodes_for picks them: AGV i
// starts at the load node of its first task (agv column, else task index).
void choose_start_nodes(const Layout& layout, const std::vector<Task>& tasks, TaskPlanCheck& check) {
  std::vector<NodeIndex> homes(check.fleet, kNoNode);
  std::vector<std::size_t> first(check.fleet, 0);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const std::size_t agv = tasks[t].agv.value_or(t);
    if (agv < check.fleet && homes[agv] == kNoNode && !tasks[t].load_nodes.empty()) {
      homes[agv] = tasks[t].load_nodes.front();
      first[agv] = t;
    }
  }
  std::vector<std::size_t> idle;
  for (std::size_t i = 0; i < check.fleet; ++i) {
    if (homes[i] == kNoNode) idle.push_back(i);
  }
  if (!idle.empty()) {
    check.problems.push_back(
        {std::nullopt, fmt::format("{} of the {} AGVs (first AGV {}) have no task; the layout has no park spots, "
                                   "so every AGV starts at its first task's load node",
                                   idle.size(), check.fleet, idle.front() + 1)});
  }
  std::vector<std::size_t> starter(layout.node_count(), check.fleet);  // AGV starting at a node
  std::vector<std::size_t> by_first(check.fleet);
  for (std::size_t i = 0; i < check.fleet; ++i) by_first[i] = i;
  std::sort(by_first.begin(), by_first.end(), [&](std::size_t a, std::size_t b) { return first[a] < first[b]; });
  bool clash = false;
  for (const std::size_t i : by_first) {
    if (homes[i] == kNoNode) continue;
    const std::size_t other = starter[homes[i]];
    if (other == check.fleet) {
      starter[homes[i]] = i;
      continue;
    }
    clash = true;
    check.problems.push_back(
        {first[i], fmt::format("task '{}' would start AGV {} at node '{}', where AGV {} starts (task '{}'): the "
                               "layout has no park spots, so every AGV starts at its first task's load node, "
                               "one AGV per node",
                               tasks[first[i]].id, i + 1, layout.node(homes[i]).id, other + 1,
                               tasks[first[other]].id)});
  }
  if (idle.empty() && !clash) check.homes = std::move(homes);
}

void choose_park_spots(const Layout& layout, const std::vector<Task>& tasks, std::size_t parks,
                       TaskPlanCheck& check) {
  if (parks >= check.fleet) {
    check.homes = default_home_nodes(layout, check.fleet);
    return;
  }
  bool pinned = false;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const std::size_t agv = tasks[t].agv.value_or(t % check.fleet);
    if (agv < parks || agv >= check.fleet) continue;  // beyond the fleet: reported already
    pinned = true;
    check.problems.push_back(
        {t, fmt::format("task '{}' needs AGV {} ({}), but the layout has {} park spots, one per AGV",
                        tasks[t].id, agv + 1, tasks[t].agv ? "its agv column" : "one AGV per task without one",
                        parks)});
  }
  if (!pinned) {
    check.problems.push_back(
        {std::nullopt, fmt::format("the fleet of {} AGVs needs as many park spots; the layout has {}", check.fleet,
                                   parks)});
  }
}

// Homes given as start nodes: the engine's own check (home_nodes_for) decides.
void take_start_nodes(const Layout& layout, const std::vector<NodeIndex>& start_nodes, TaskPlanCheck& check) {
  try {
    check.homes = home_nodes_for(layout, {}, check.fleet, start_nodes);
  } catch (const std::invalid_argument& refusal) {
    check.problems.push_back({std::nullopt, refusal.what()});
  }
}

// One AGV's tasks in release order, each leg along aisle directions.
void chain_tasks(const Layout& layout, const std::vector<Task>& tasks, std::size_t agv,
                 const std::vector<std::size_t>& own, ReachabilityCache& reach, bool parks, TaskPlanCheck& check) {
  const NodeIndex home = check.homes[agv];
  std::set<NodeIndex> at{home};
  std::optional<std::size_t> previous;
  auto reaches_from = [&](const std::set<NodeIndex>& sources, NodeIndex to) {
    return std::any_of(sources.begin(), sources.end(), [&](NodeIndex from) { return reach.reaches(from, to); });
  };
  for (const std::size_t t : own) {
    const Task& task = tasks[t];
    std::set<NodeIndex> loads, unloads;
    for (const NodeIndex load : task.load_nodes) {
      if (reaches_from(at, load)) loads.insert(load);
    }
    for (const NodeIndex unload : task.unload_nodes) {
      if (reaches_from(loads, unload)) unloads.insert(unload);
    }
    if (unloads.empty()) {
      const std::string from = previous ? fmt::format("the unload of its previous task '{}'", tasks[*previous].id)
                                        : fmt::format("{} '{}'", where_home(parks), layout.node(home).id);
      const std::string leg = loads.empty() ? fmt::format("from {} to load '{}'", from, task.load_name)
                                            : fmt::format("from load '{}' to unload '{}'", task.load_name,
                                                          task.unload_name);
      check.problems.push_back(
          {t, fmt::format("task '{}' cannot be carried out by AGV {}: no route {}", task.id, agv + 1, leg)});
      return;
    }
    at = std::move(unloads);
    previous = t;
  }
  if (previous && !reaches_from(at, home)) {
    check.problems.push_back(
        {*previous, fmt::format("AGV {} cannot get back to {} '{}' after task '{}': no route from unload '{}'",
                                agv + 1, where_home(parks), layout.node(home).id, tasks[*previous].id,
                                tasks[*previous].unload_name)});
  }
}

// Every AGV's own tasks (its agv, else index % fleet), in release order.
void chain_all(const Layout& layout, const std::vector<Task>& tasks, bool parks, TaskPlanCheck& check) {
  std::vector<std::vector<std::size_t>> by_agv(check.fleet);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_agv[tasks[t].agv.value_or(t % check.fleet) % check.fleet].push_back(t);
  }
  ReachabilityCache reach(layout);
  for (std::size_t agv = 0; agv < check.fleet; ++agv) {
    auto& own = by_agv[agv];
    std::stable_sort(own.begin(), own.end(), [&](std::size_t a, std::size_t b) {
      return tasks[a].release_s < tasks[b].release_s;
    });
    chain_tasks(layout, tasks, agv, own, reach, parks, check);
  }
}

}  // namespace

TaskPlanCheck check_task_plan(const Layout& layout, const std::vector<Task>& tasks, std::size_t agv_count,
                              const std::vector<NodeIndex>& start_nodes) {
  TaskPlanCheck check;
  check.fleet = agv_count ? agv_count : fleet_size_for(tasks);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    if (tasks[t].agv && *tasks[t].agv >= check.fleet) {
      check.problems.push_back({t, fmt::format("task '{}' is fixed to AGV {} but the fleet has {}", tasks[t].id,
                                               *tasks[t].agv + 1, check.fleet)});
    }
  }
  if (check.fleet == 0) return check;
  const std::size_t parks = layout.nodes_of_kind(NodeKind::park).size();
  if (!start_nodes.empty()) {
    take_start_nodes(layout, start_nodes, check);
  } else if (parks > 0) {
    choose_park_spots(layout, tasks, parks, check);
  } else {
    choose_start_nodes(layout, tasks, check);
  }
  if (!check.homes.empty()) chain_all(layout, tasks, parks > 0 && start_nodes.empty(), check);
  // Fleet-wide problems first, then by task.
  auto order = [](const TaskPlanProblem& p) { return p.task ? *p.task + 1 : 0; };
  std::stable_sort(check.problems.begin(), check.problems.end(),
                   [&](const TaskPlanProblem& a, const TaskPlanProblem& b) { return order(a) < order(b); });
  return check;
}

}  // namespace agvsim
