#include "agvsim/core/lower_bound.hpp"

#include "unserved_task.hpp"

#include "agvsim/core/cost_field_cache.hpp"
#include "agvsim/core/dispatch.hpp"
#include "agvsim/graph/connectivity.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <limits>
#include <map>
#include <numeric>
#include <tuple>
#include <utility>

namespace agvsim {
namespace {

// What the engine charges for driving each arc forward at cruise speed with
// the payload (SimulationEngine::on_arrive), per arc slot.
ArcCosts energy_costs(const Layout& layout, const MotionConfig& motion, const EnergyModel& energy,
                      double payload_kg) {
  const bool accelerate = motion.acceleration_mps2 > 0.0;
  return ArcCosts::from_function(layout, [&](NodeIndex, const Arc& arc) {
    const double v = cruise_speed_mps(motion, arc, false);
    return energy.drive_j(arc.length_m, v, payload_kg, accelerate);
  });
}

// Energy-cheapest cost from every node to each target: one bounded cache of
// reverse fields per payload (cost_field_cache.hpp).
class LegCosts {
 public:
  LegCosts(const Layout& layout, const MotionConfig& motion, const EnergyModel& energy)
      : layout_(&layout), motion_(&motion), energy_(&energy) {}

  double cost(NodeIndex from, NodeIndex to, double payload_kg) {
    auto it = fields_.find(payload_kg);
    if (it == fields_.end()) {
      it = fields_
               .emplace(std::piecewise_construct, std::forward_as_tuple(payload_kg),
                        std::forward_as_tuple(*layout_, energy_costs(*layout_, *motion_, *energy_, payload_kg)))
               .first;
    }
    return it->second.cost(from, to);
  }

 private:
  const Layout* layout_;
  const MotionConfig* motion_;
  const EnergyModel* energy_;
  std::map<double, CostFieldCache> fields_;
};

// The node set of an alias in one order, so that {A, B} and {B, A} share a field.
std::vector<NodeIndex> sorted_set(std::vector<NodeIndex> nodes) {
  std::ranges::sort(nodes);
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

}  // namespace

double energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                            const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                            const EnergyModel& energy, ChainEnd end) {
  if (homes.empty()) return 0.0;
  LegCosts legs(layout, motion, energy);
  std::vector<std::vector<std::size_t>> by_agv(homes.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_agv[tasks[t].agv.value_or(t % homes.size()) % homes.size()].push_back(t);
  }
  const double service_j =
      energy.stationary_j(motion.load_duration_s) + energy.stationary_j(motion.unload_duration_s);
  double total_j = 0.0;
  for (std::size_t agv = 0; agv < homes.size(); ++agv) {
    auto& list = by_agv[agv];
    if (list.empty()) continue;
    std::stable_sort(list.begin(), list.end(), [&](std::size_t a, std::size_t b) {
      return tasks[a].release_s < tasks[b].release_s;
    });
    // Dynamic programme over the candidate end nodes of each task.
    std::map<NodeIndex, double> at{{homes[agv], 0.0}};
    for (std::size_t t : list) {
      const Task& task = tasks[t];
      const double payload = task.payload_kg.value_or(energy.config().default_payload_kg);
      std::map<NodeIndex, double> next;
      for (NodeIndex load : task.load_nodes) {
        double to_load = std::numeric_limits<double>::infinity();
        for (const auto& [from, so_far] : at) to_load = std::min(to_load, so_far + legs.cost(from, load, 0.0));
        for (NodeIndex unload : task.unload_nodes) {
          const double c = to_load + legs.cost(load, unload, payload) + service_j;
          auto [it, inserted] = next.emplace(unload, c);
          if (!inserted) it->second = std::min(it->second, c);
        }
      }
      if (std::all_of(next.begin(), next.end(), [](const auto& kv) { return !std::isfinite(kv.second); })) {
        refuse_unserved_task(layout, task, agv, homes[agv]);
      }
      at = std::move(next);
    }
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [from, so_far] : at) {
      best = std::min(best, so_far + (end == ChainEnd::home ? legs.cost(from, homes[agv], 0.0) : 0.0));
    }
    if (!std::isfinite(best)) refuse_no_way_home(layout, agv, homes[agv]);
    total_j += best;
  }
  return total_j;
}

double order_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                  const MotionConfig& motion, const EnergyModel& energy) {
  // A shift repeats its drop-off points: the orders sharing a set of unload
  // nodes and a payload share one reverse search from that set, stopped as
  // soon as each of their load nodes is settled (a few hundred searches for
  // tens of thousands of orders, none kept afterwards). Its value at a load
  // node is the cheapest leg to any of the unloads, bit for bit the minimum
  // of the per-unload tables (cost_field_cache.hpp).
  std::map<std::pair<double, std::vector<NodeIndex>>, std::vector<std::size_t>> by_drop;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const double payload = tasks[t].payload_kg.value_or(energy.config().default_payload_kg);
    by_drop[{payload, sorted_set(tasks[t].unload_nodes)}].push_back(t);
  }
  ReverseCostSearch search(layout);
  std::map<double, ArcCosts> costs_by_payload;
  std::vector<bool> wanted(layout.node_count(), false);
  std::vector<double> leg_j(tasks.size(), std::numeric_limits<double>::infinity());
  for (const auto& [drop, orders] : by_drop) {
    const auto& [payload, unloads] = drop;
    auto costs = costs_by_payload.find(payload);
    if (costs == costs_by_payload.end()) {
      costs = costs_by_payload.emplace(payload, energy_costs(layout, motion, energy, payload)).first;
    }
    std::size_t left = 0;  // load nodes wanted and not yet settled
    for (const std::size_t t : orders) {
      for (const NodeIndex load : tasks[t].load_nodes) {
        if (!wanted[load]) ++left;
        wanted[load] = true;
      }
    }
    search.start(unloads, costs->second);
    while (left > 0) {
      const std::optional<SettledNode> settled = search.next();
      if (!settled) break;
      if (wanted[settled->node]) --left;
    }
    for (const std::size_t t : orders) {
      for (const NodeIndex load : tasks[t].load_nodes) {
        leg_j[t] = std::min(leg_j[t], search.settled_cost(load));
        wanted[load] = false;
      }
    }
  }
  const double service_j =
      energy.stationary_j(motion.load_duration_s) + energy.stationary_j(motion.unload_duration_s);
  return sum_order_legs_j(tasks, leg_j, service_j);
}

namespace {

// Cheapest cost of a leg, 0 when it has none: a run's records name only
// nodes its AGVs drove between, but a bound must never be infinite.
double finite_or_zero(double cost_j) { return std::isfinite(cost_j) ? cost_j : 0.0; }

}  // namespace

double energy_lower_bound_done_j(const Layout& layout, const std::vector<Task>& tasks, const RunResult& result,
                                 const MotionConfig& motion, const EnergyModel& energy, bool empty_legs) {
  LegCosts legs(layout, motion, energy);
  const double load_j = energy.stationary_j(motion.load_duration_s);
  const double unload_j = energy.stationary_j(motion.unload_duration_s);
  // Per AGV, the records it loaded, in the order it loaded them.
  std::vector<std::vector<const TaskRecord*>> by_agv(result.agvs.size());
  for (const TaskRecord& rec : result.tasks) {
    const bool loaded = rec.pickup_s && rec.load_node != kNoNode;
    if (!loaded || !rec.agv || *rec.agv >= by_agv.size()) continue;
    if (rec.complete_s && rec.unload_node == kNoNode) continue;  // not a record a run writes
    by_agv[*rec.agv].push_back(&rec);
  }
  double total_j = 0.0;
  for (std::size_t agv = 0; agv < by_agv.size(); ++agv) {
    auto& list = by_agv[agv];
    std::stable_sort(list.begin(), list.end(),
                     [](const TaskRecord* a, const TaskRecord* b) { return *a->pickup_s < *b->pickup_s; });
    NodeIndex at = result.agvs[agv].home_node;
    for (const TaskRecord* rec : list) {
      if (empty_legs && at != kNoNode) total_j += finite_or_zero(legs.cost(at, rec->load_node, 0.0));
      total_j += load_j;
      at = rec->load_node;
      if (!rec->complete_s) continue;  // loaded, not delivered: its loading was spent, the rest not
      const double payload =
          rec->task < tasks.size() ? tasks[rec->task].payload_kg.value_or(energy.config().default_payload_kg)
                                   : energy.config().default_payload_kg;
      total_j += finite_or_zero(legs.cost(rec->load_node, rec->unload_node, payload)) + unload_j;
      at = rec->unload_node;
    }
  }
  return total_j;
}

void check_tasks_reachable(const Layout& layout, const std::vector<Task>& tasks,
                           const std::vector<NodeIndex>& homes, bool fixed_agvs) {
  // Reachability alone (one search per strong component, none on a strongly
  // connected layout), with the refusals and the order of the bounds above.
  ReachabilityCache reach(layout);
  if (!fixed_agvs) {
    for (const Task& task : tasks) {
      const bool served = std::ranges::any_of(task.load_nodes, [&](NodeIndex load) {
        return std::ranges::any_of(task.unload_nodes, [&](NodeIndex unload) { return reach.reaches(load, unload); });
      });
      if (!served) refuse_unserved_order(task);
    }
    return;
  }
  if (homes.empty()) return;
  std::vector<std::vector<std::size_t>> by_agv(homes.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_agv[tasks[t].agv.value_or(t % homes.size()) % homes.size()].push_back(t);
  }
  for (std::size_t agv = 0; agv < homes.size(); ++agv) {
    auto& list = by_agv[agv];
    if (list.empty()) continue;
    std::stable_sort(list.begin(), list.end(),
                     [&](std::size_t a, std::size_t b) { return tasks[a].release_s < tasks[b].release_s; });
    std::vector<NodeIndex> at{homes[agv]};  // where the AGV may stand after its tasks so far
    for (const std::size_t t : list) {
      const Task& task = tasks[t];
      std::vector<NodeIndex> loads;
      for (const NodeIndex load : task.load_nodes) {
        if (std::ranges::any_of(at, [&](NodeIndex from) { return reach.reaches(from, load); })) loads.push_back(load);
      }
      std::vector<NodeIndex> next;
      for (const NodeIndex unload : task.unload_nodes) {
        if (std::ranges::any_of(loads, [&](NodeIndex load) { return reach.reaches(load, unload); })) {
          next.push_back(unload);
        }
      }
      if (next.empty()) refuse_unserved_task(layout, task, agv, homes[agv]);
      at = std::move(next);
    }
    if (std::ranges::none_of(at, [&](NodeIndex from) { return reach.reaches(from, homes[agv]); })) {
      refuse_no_way_home(layout, agv, homes[agv]);
    }
  }
}

LowerBoundComparison compare_with_lower_bound(const RunResult& result, std::size_t task_count,
                                              std::optional<double> work_done_bound_j) {
  LowerBoundComparison c;
  const bool finished = result.status == RunStatus::completed && result.tasks_completed >= task_count &&
                        result.orders_refused == 0;
  if (finished) {
    c.basis = BoundBasis::every_task;
    c.bound_j = result.energy_lower_bound_j;
  } else if (work_done_bound_j) {
    c.basis = BoundBasis::work_done;
    c.bound_j = *work_done_bound_j;
  } else {
    return c;
  }
  // Energy below its own bound means the bound does not fit this run (e.g.
  // a model changed between them): no number rather than a wrong one.
  if (c.bound_j > 0.0 && result.total_energy_j >= c.bound_j) c.ratio = result.total_energy_j / c.bound_j;
  return c;
}

LowerBoundComparison compare_with_lower_bound(const Layout& layout, const std::vector<Task>& tasks,
                                              const RunResult& result, const MotionConfig& motion,
                                              const EnergyModel& energy) {
  const LowerBoundComparison whole = compare_with_lower_bound(result, tasks.size(), std::nullopt);
  if (whole.basis == BoundBasis::every_task) return whole;
  bool fixed_agvs = false;
  try {
    fixed_agvs = make_dispatcher(result.dispatcher)->uses_fixed_agv();
  } catch (const std::invalid_argument&) {
    // A dispatcher the factory does not know: without empty legs it stays a bound.
  }
  return compare_with_lower_bound(result, tasks.size(),
                                  energy_lower_bound_done_j(layout, tasks, result, motion, energy, fixed_agvs));
}

}  // namespace agvsim
