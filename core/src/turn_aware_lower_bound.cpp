#include "agvsim/core/turn_aware_lower_bound.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <queue>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace agvsim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Where an AGV stands, which way it faces, and what getting there cost.
struct Pose {
  NodeIndex node = kNoNode;
  std::optional<double> heading_rad;  // nullopt: free (an order's AGV may arrive facing any way)
  double cost_j = 0.0;
};

// Dijkstra over poses. The layout's arcs are numbered; the pose after
// driving arc i forward is state 2i, after driving it in reverse 2i + 1:
// the arc and the direction fix both the node and the heading.
class PoseSearch {
 public:
  PoseSearch(const Layout& layout, const MotionConfig& motion, const EnergyModel& energy)
      : layout_(&layout), motion_(&motion), energy_(&energy) {
    out_begin_.reserve(layout.node_count() + 1);
    for (NodeIndex n = 0; n < layout.node_count(); ++n) {
      out_begin_.push_back(arcs_.size());
      for (const Arc& arc : layout.arcs_from(n)) arcs_.push_back({n, arc});
    }
    out_begin_.push_back(arcs_.size());
    cost_.assign(2 * arcs_.size(), kInfinity);
    heading_.assign(2 * arcs_.size(), 0.0);
    settled_.assign(2 * arcs_.size(), false);
    is_target_.assign(layout.node_count(), false);
  }

  // Every pose at one of `targets` reachable from `from`, each at its
  // cheapest cost; a pose of `from` already at a target is one of them (a
  // leg of length 0). Empty when no target is reachable.
  std::vector<Pose> arrivals(const std::vector<Pose>& from, const std::vector<NodeIndex>& targets,
                             double payload_kg) {
    std::fill(cost_.begin(), cost_.end(), kInfinity);
    std::fill(settled_.begin(), settled_.end(), false);
    std::size_t target_states = 0;
    for (NodeIndex t : targets) {
      if (is_target_[t]) continue;
      is_target_[t] = true;
      target_states += 2 * layout_->arcs_into(t).size();
    }
    std::vector<Pose> found;
    Queue queue;
    for (const Pose& p : from) {
      if (is_target_[p.node]) found.push_back(p);
      relax_from(p, payload_kg, queue);
    }
    std::size_t settled_targets = 0;
    while (!queue.empty() && settled_targets < target_states) {
      const auto [cost_j, state] = queue.top();
      queue.pop();
      if (settled_[state] || cost_j > cost_[state]) continue;
      settled_[state] = true;
      const Pose pose{arcs_[state / 2].arc.to, heading_[state], cost_j};
      if (is_target_[pose.node]) {
        found.push_back(pose);
        ++settled_targets;
      }
      relax_from(pose, payload_kg, queue);
    }
    for (NodeIndex t : targets) is_target_[t] = false;
    return found;
  }

 private:
  struct NumberedArc {
    NodeIndex tail = kNoNode;
    Arc arc;
  };
  using Entry = std::pair<double, std::size_t>;  // cost, state
  using Queue = std::priority_queue<Entry, std::vector<Entry>, std::greater<>>;

  // Drives every arc out of the pose's node as the engine would from its
  // heading (a free heading: forward or reverse, without a turn).
  void relax_from(const Pose& pose, double payload_kg, Queue& queue) {
    for (std::size_t i = out_begin_[pose.node]; i < out_begin_[pose.node + 1]; ++i) {
      const Arc& arc = arcs_[i].arc;
      if (!pose.heading_rad) {
        const double edge_rad = heading_rad_of(*layout_, pose.node, arc.to);
        relax(2 * i, pose.cost_j + drive_j(arc, false, payload_kg), edge_rad, queue);
        if (motion_->max_reverse_speed_mps > 0.0) {
          relax(2 * i + 1, pose.cost_j + drive_j(arc, true, payload_kg),
                std::remainder(edge_rad + std::numbers::pi, 2 * std::numbers::pi), queue);
        }
        continue;
      }
      const std::optional<Maneuver> m = maneuver_to(*layout_, pose.node, *pose.heading_rad, arc.to);
      if (!m) continue;
      const double turn_j =
          std::abs(m->turn_rad) > 0.0 ? energy_->turn_j(m->turn_rad, motion_->max_turn_rate_radps, payload_kg) : 0.0;
      relax(2 * i + (m->reverse ? 1 : 0), pose.cost_j + turn_j + drive_j(arc, m->reverse, payload_kg),
            m->new_heading_rad, queue);
    }
  }

  void relax(std::size_t state, double cost_j, double heading_rad, Queue& queue) {
    if (settled_[state] || cost_j >= cost_[state]) return;
    cost_[state] = cost_j;
    heading_[state] = heading_rad;
    queue.push({cost_j, state});
  }

  // What the engine charges on arrival (SimulationEngine::on_arrive).
  double drive_j(const Arc& arc, bool reverse, double payload_kg) const {
    return energy_->drive_j(arc.length_m, cruise_speed_mps(*motion_, arc, reverse), payload_kg,
                            motion_->acceleration_mps2 > 0.0);
  }

  const Layout* layout_;
  const MotionConfig* motion_;
  const EnergyModel* energy_;
  std::vector<NumberedArc> arcs_;
  std::vector<std::size_t> out_begin_;  // arcs_[out_begin_[n] .. out_begin_[n + 1]) leave node n
  std::vector<double> cost_;             // by state, for the query running
  std::vector<double> heading_;          // by state: the heading it was reached with
  std::vector<bool> settled_;
  std::vector<bool> is_target_;          // by node, for the query running
};

void add_to_each(std::vector<Pose>& poses, double energy_j) {
  for (Pose& p : poses) p.cost_j += energy_j;
}

double cheapest(const std::vector<Pose>& poses) {
  double best = kInfinity;
  for (const Pose& p : poses) best = std::min(best, p.cost_j);
  return best;
}

}  // namespace

double start_heading_rad(const Layout& layout, NodeIndex home) {
  const auto arcs = layout.arcs_from(home);
  return arcs.empty() ? 0.0 : heading_rad_of(layout, home, arcs.front().to);
}

double turn_aware_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                       const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                                       const EnergyModel& energy) {
  if (homes.empty()) return 0.0;
  PoseSearch search(layout, motion, energy);
  std::vector<std::vector<std::size_t>> by_agv(homes.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_agv[tasks[t].agv.value_or(t % homes.size()) % homes.size()].push_back(t);
  }
  const double load_j = energy.stationary_j(motion.load_duration_s);
  const double unload_j = energy.stationary_j(motion.unload_duration_s);
  double total_j = 0.0;
  for (std::size_t agv = 0; agv < homes.size(); ++agv) {
    auto& list = by_agv[agv];
    if (list.empty()) continue;
    // The order energy_lower_bound_j assumes.
    std::stable_sort(list.begin(), list.end(),
                     [&](std::size_t a, std::size_t b) { return tasks[a].release_s < tasks[b].release_s; });
    std::vector<Pose> at{{homes[agv], start_heading_rad(layout, homes[agv]), 0.0}};
    for (std::size_t t : list) {
      const Task& task = tasks[t];
      std::vector<Pose> loaded = search.arrivals(at, task.load_nodes, 0.0);
      add_to_each(loaded, load_j);
      at = search.arrivals(loaded, task.unload_nodes, task.payload_kg.value_or(energy.config().default_payload_kg));
      add_to_each(at, unload_j);
      if (at.empty()) {
        throw std::invalid_argument(fmt::format(
            "task '{}' cannot be carried out by AGV {}: no route from its park spot {} through {} to {}", task.id,
            agv + 1, layout.node(homes[agv]).id, task.load_name, task.unload_name));
      }
    }
    const double best = cheapest(search.arrivals(at, {homes[agv]}, 0.0));
    if (!std::isfinite(best)) {
      throw std::invalid_argument(fmt::format("AGV {} cannot return to its park spot {} after its last task",
                                              agv + 1, layout.node(homes[agv]).id));
    }
    total_j += best;
  }
  return total_j;
}

double turn_aware_order_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                             const MotionConfig& motion, const EnergyModel& energy) {
  PoseSearch search(layout, motion, energy);
  const double service_j =
      energy.stationary_j(motion.load_duration_s) + energy.stationary_j(motion.unload_duration_s);
  // A shift repeats its racks and doors: one search per distinct set of load
  // nodes and payload, to every drop-off its orders name at once. A pose's
  // cost does not depend on the targets (they only tell the search when to
  // stop), so each leg gets the value its own search would give.
  using Leg = std::pair<std::vector<NodeIndex>, double>;  // load nodes, payload
  std::map<Leg, std::vector<std::size_t>> by_pickup;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_pickup[{tasks[t].load_nodes, tasks[t].payload_kg.value_or(energy.config().default_payload_kg)}].push_back(t);
  }
  std::vector<double> leg_j(tasks.size(), kInfinity);
  std::vector<bool> is_drop(layout.node_count(), false);
  for (const auto& [pickup, orders] : by_pickup) {
    std::vector<NodeIndex> drops;
    for (const std::size_t t : orders) drops.insert(drops.end(), tasks[t].unload_nodes.begin(), tasks[t].unload_nodes.end());
    std::vector<Pose> starts;
    for (const NodeIndex load : pickup.first) starts.push_back({load, std::nullopt, 0.0});
    const std::vector<Pose> found = search.arrivals(starts, drops, pickup.second);
    for (const std::size_t t : orders) {
      for (const NodeIndex unload : tasks[t].unload_nodes) is_drop[unload] = true;
      for (const Pose& p : found) {
        if (is_drop[p.node]) leg_j[t] = std::min(leg_j[t], p.cost_j);
      }
      for (const NodeIndex unload : tasks[t].unload_nodes) is_drop[unload] = false;
    }
  }
  double total_j = 0.0;
  for (std::size_t t = 0; t < tasks.size(); ++t) {  // summed in task order, as always
    if (!std::isfinite(leg_j[t])) {
      throw std::invalid_argument(fmt::format("task '{}' cannot be carried out: no route from {} to {}",
                                              tasks[t].id, tasks[t].load_name, tasks[t].unload_name));
    }
    total_j += leg_j[t] + service_j;
  }
  return total_j;
}

}  // namespace agvsim
