#include "agvsim/core/turn_aware_lower_bound.hpp"

#include "unserved_task.hpp"

#include "agvsim/graph/geometry.hpp"


#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <queue>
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
      for (const Arc& arc : layout.arcs_from(n)) {
        // The arc's heading and the one driving it in reverse leaves, once
        // (maneuver_to would compute them for every relaxation).
        const double edge_rad = heading_rad_of(layout, n, arc.to);
        arcs_.push_back({n, arc, edge_rad, std::remainder(edge_rad + std::numbers::pi, 2 * std::numbers::pi)});
      }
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
    begin(payload_kg);
    std::size_t target_states = 0;
    for (NodeIndex t : targets) {
      if (is_target_[t]) continue;
      is_target_[t] = true;
      target_states += 2 * layout_->arcs_into(t).size();
    }
    std::vector<Pose> found;
    for (const Pose& p : from) {
      if (is_target_[p.node]) found.push_back(p);
      relax_from(p);
    }
    std::size_t settled_targets = 0;
    while (settled_targets < target_states) {
      const std::optional<Pose> pose = settle_next();
      if (!pose) break;
      if (is_target_[pose->node]) {
        found.push_back(*pose);
        ++settled_targets;
      }
    }
    for (NodeIndex t : targets) is_target_[t] = false;
    return found;
  }

  // For each set of nodes, the cost of the cheapest pose at one of them
  // reachable from `from` (infinity when none is): the first such pose the
  // search settles, since it settles them in order of cost, so it stops once
  // every set has one. The value cheapest(arrivals(from, set)) would give.
  std::vector<double> cheapest_arrivals(const std::vector<Pose>& from,
                                        const std::vector<std::vector<NodeIndex>>& target_sets, double payload_kg) {
    begin(payload_kg);
    std::vector<double> cheapest_j(target_sets.size(), kInfinity);
    std::vector<std::vector<std::size_t>> sets_at;  // by marked node: the sets it belongs to
    for (std::size_t k = 0; k < target_sets.size(); ++k) {
      for (const NodeIndex t : target_sets[k]) {
        if (!is_target_[t]) {
          is_target_[t] = true;
          set_index_[t] = sets_at.size();
          sets_at.emplace_back();
        }
        sets_at[set_index_[t]].push_back(k);
      }
    }
    std::size_t open = target_sets.size();
    const auto arrive = [&](const Pose& p) {
      if (!is_target_[p.node]) return;
      for (const std::size_t k : sets_at[set_index_[p.node]]) {
        if (cheapest_j[k] == kInfinity) --open;
        cheapest_j[k] = std::min(cheapest_j[k], p.cost_j);
      }
    };
    for (const Pose& p : from) {
      arrive(p);
      relax_from(p);
    }
    while (open > 0) {
      const std::optional<Pose> pose = settle_next();
      if (!pose) break;
      arrive(*pose);
    }
    for (const auto& set : target_sets) {
      for (const NodeIndex t : set) is_target_[t] = false;
    }
    return cheapest_j;
  }

 private:
  struct NumberedArc {
    NodeIndex tail = kNoNode;
    Arc arc;
    double heading_rad = 0.0;          // driving it forward
    double reverse_heading_rad = 0.0;  // the heading an AGV driving it in reverse keeps
  };
  using Entry = std::pair<double, std::size_t>;  // cost, state
  using Queue = std::priority_queue<Entry, std::vector<Entry>, std::greater<>>;

  void begin(double payload_kg) {
    std::fill(cost_.begin(), cost_.end(), kInfinity);
    std::fill(settled_.begin(), settled_.end(), false);
    queue_ = Queue();
    if (set_index_.size() != layout_->node_count()) set_index_.assign(layout_->node_count(), 0);
    if (payload_kg_ != payload_kg || drive_j_.empty()) {
      // What the engine charges on arrival (SimulationEngine::on_arrive), per state.
      payload_kg_ = payload_kg;
      drive_j_.resize(2 * arcs_.size());
      for (std::size_t i = 0; i < arcs_.size(); ++i) {
        drive_j_[2 * i] = drive_j(arcs_[i].arc, false, payload_kg);
        drive_j_[2 * i + 1] = motion_->max_reverse_speed_mps > 0.0 ? drive_j(arcs_[i].arc, true, payload_kg) : kInfinity;
      }
    }
  }

  std::optional<Pose> settle_next() {
    while (!queue_.empty()) {
      const auto [cost_j, state] = queue_.top();
      queue_.pop();
      if (settled_[state] || cost_j > cost_[state]) continue;
      settled_[state] = true;
      const Pose pose{arcs_[state / 2].arc.to, heading_[state], cost_j};
      relax_from(pose);
      return pose;
    }
    return std::nullopt;
  }

  // Drives every arc out of the pose's node as the engine would from its
  // heading (a free heading: forward or reverse, without a turn).
  void relax_from(const Pose& pose) {
    for (std::size_t i = out_begin_[pose.node]; i < out_begin_[pose.node + 1]; ++i) {
      const NumberedArc& a = arcs_[i];
      if (!pose.heading_rad) {
        relax(2 * i, pose.cost_j + drive_j_[2 * i], a.heading_rad);
        if (motion_->max_reverse_speed_mps > 0.0) {
          relax(2 * i + 1, pose.cost_j + drive_j_[2 * i + 1], a.reverse_heading_rad);
        }
        continue;
      }
      // The maneuver maneuver_to makes (motion.cpp, make_maneuver): turn to
      // the arc's heading, or drive it in reverse when it lies behind.
      double turn_rad = turn_angle_rad(*pose.heading_rad, a.heading_rad);
      const bool reverse = action_for_relative_angle(turn_rad) == Action::backward;
      if (reverse) turn_rad = turn_angle_rad(*pose.heading_rad, a.heading_rad + std::numbers::pi);
      const double turn_j =
          std::abs(turn_rad) > 0.0 ? energy_->turn_j(turn_rad, motion_->max_turn_rate_radps, payload_kg_) : 0.0;
      const std::size_t state = 2 * i + (reverse ? 1 : 0);
      relax(state, pose.cost_j + turn_j + (reverse ? drive_j(a.arc, true, payload_kg_) : drive_j_[state]),
            reverse ? a.reverse_heading_rad : a.heading_rad);
    }
  }

  void relax(std::size_t state, double cost_j, double heading_rad) {
    if (settled_[state] || cost_j >= cost_[state]) return;
    cost_[state] = cost_j;
    heading_[state] = heading_rad;
    queue_.push({cost_j, state});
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
  std::vector<std::size_t> set_index_;   // by target node, for cheapest_arrivals
  Queue queue_;
  double payload_kg_ = 0.0;
  std::vector<double> drive_j_;          // by state, at payload_kg_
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
      if (at.empty()) refuse_unserved_task(layout, task, agv, homes[agv]);
    }
    const double best = cheapest(search.arrivals(at, {homes[agv]}, 0.0));
    if (!std::isfinite(best)) refuse_no_way_home(layout, agv, homes[agv]);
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
  // nodes and payload, to every drop-off its orders name at once, stopped
  // when each has its cheapest arrival. A pose's cost does not depend on the
  // targets (they only tell the search when to stop), so each leg gets the
  // value its own search would give.
  using Leg = std::pair<std::vector<NodeIndex>, double>;  // load nodes, payload
  std::map<Leg, std::vector<std::size_t>> by_pickup;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_pickup[{tasks[t].load_nodes, tasks[t].payload_kg.value_or(energy.config().default_payload_kg)}].push_back(t);
  }
  std::vector<double> leg_j(tasks.size(), kInfinity);
  for (const auto& [pickup, orders] : by_pickup) {
    std::map<std::vector<NodeIndex>, std::size_t> drop_index;
    std::vector<std::vector<NodeIndex>> drops;
    for (const std::size_t t : orders) {
      if (drop_index.try_emplace(tasks[t].unload_nodes, drops.size()).second) drops.push_back(tasks[t].unload_nodes);
    }
    std::vector<Pose> starts;
    for (const NodeIndex load : pickup.first) starts.push_back({load, std::nullopt, 0.0});
    const std::vector<double> cheapest_j = search.cheapest_arrivals(starts, drops, pickup.second);
    for (const std::size_t t : orders) leg_j[t] = cheapest_j[drop_index.at(tasks[t].unload_nodes)];
  }
  return sum_order_legs_j(tasks, leg_j, service_j);
}

}  // namespace agvsim
