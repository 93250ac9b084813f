#include "agvsim/core/lower_bound.hpp"

#include "agvsim/core/dispatch.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <limits>
#include <map>
#include <numeric>

namespace agvsim {
namespace {

// Energy-cheapest cost from every node to each target, cached per payload.
class LegCosts {
 public:
  LegCosts(const Layout& layout, const MotionConfig& motion, const EnergyModel& energy)
      : layout_(&layout), motion_(&motion), energy_(&energy), planner_(layout) {}

  double cost(NodeIndex from, NodeIndex to, double payload_kg) {
    auto& table = tables_[{to, payload_kg}];
    if (table.empty()) table = planner_.costs_to(to, costs_for(payload_kg));
    return table[from];
  }

 private:
  const ArcCosts& costs_for(double payload_kg) {
    auto it = arc_costs_.find(payload_kg);
    if (it == arc_costs_.end()) {
      const bool accelerate = motion_->acceleration_mps2 > 0.0;
      it = arc_costs_
               .emplace(payload_kg, ArcCosts::from_function(*layout_, [&](NodeIndex, const Arc& arc) {
                 const double v = cruise_speed_mps(*motion_, arc, false);
                 return energy_->drive_j(arc.length_m, v, payload_kg, accelerate);
               }))
               .first;
    }
    return it->second;
  }

  const Layout* layout_;
  const MotionConfig* motion_;
  const EnergyModel* energy_;
  RoutePlanner planner_;
  std::map<double, ArcCosts> arc_costs_;
  std::map<std::pair<NodeIndex, double>, std::vector<double>> tables_;
};

}  // namespace

double energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                            const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                            const EnergyModel& energy) {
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
        throw std::invalid_argument(fmt::format(
            "task '{}' cannot be carried out by AGV {}: no route from its park spot {} through {} to {}",
            task.id, agv + 1, layout.node(homes[agv]).id, task.load_name, task.unload_name));
      }
      at = std::move(next);
    }
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [from, so_far] : at) best = std::min(best, so_far + legs.cost(from, homes[agv], 0.0));
    if (!std::isfinite(best)) {
      throw std::invalid_argument(fmt::format("AGV {} cannot return to its park spot {} after its last task",
                                              agv + 1, layout.node(homes[agv]).id));
    }
    total_j += best;
  }
  return total_j;
}

double order_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                  const MotionConfig& motion, const EnergyModel& energy) {
  LegCosts legs(layout, motion, energy);
  const double service_j =
      energy.stationary_j(motion.load_duration_s) + energy.stationary_j(motion.unload_duration_s);
  double total_j = 0.0;
  for (const Task& task : tasks) {
    const double payload = task.payload_kg.value_or(energy.config().default_payload_kg);
    double best = std::numeric_limits<double>::infinity();
    for (NodeIndex load : task.load_nodes) {
      for (NodeIndex unload : task.unload_nodes) best = std::min(best, legs.cost(load, unload, payload));
    }
    if (!std::isfinite(best)) {
      throw std::invalid_argument(fmt::format("task '{}' cannot be carried out: no route from {} to {}",
                                              task.id, task.load_name, task.unload_name));
    }
    total_j += best + service_j;
  }
  return total_j;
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
