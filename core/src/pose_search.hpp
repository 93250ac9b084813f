// Dijkstra over an AGV's poses (node and heading) in the engine's own
// motion, for the lower bounds that count turns (turn_aware_lower_bound.cpp,
// capacity_lower_bound.cpp). Private to the core library.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/graph/geometry.hpp"
#include "agvsim/graph/layout.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>
#include <utility>
#include <vector>

namespace agvsim::pose_search {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Where an AGV stands, which way it faces, and what getting there cost.
struct Pose {
  NodeIndex node = kNoNode;
  std::optional<double> heading_rad;  // nullopt: free (an order's AGV may arrive facing any way)
  double cost_j = 0.0;
};

// A maneuver costs per_j times its energy (turn_j + drive_j, what the
// engine books) plus per_s times its duration (turn, then drive). The
// default is its energy; {0, 1} its time; {1, -P_rest} what it costs
// beyond standing the same seconds (capacity_lower_bound.cpp). Every
// maneuver must cost >= 0 under the weights (Dijkstra).
struct ManeuverWeights {
  double per_j = 1.0;
  double per_s = 0.0;
  bool operator==(const ManeuverWeights&) const = default;
};

// Dijkstra over poses. The layout's arcs are numbered; the pose after
// driving arc i forward is state 2i, after driving it in reverse 2i + 1:
// the arc and the direction fix both the node and the heading.
class PoseSearch {
 public:
  using Weights = ManeuverWeights;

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
                             double payload_kg, Weights weights = {}) {
    begin(payload_kg, weights);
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

  void begin(double payload_kg, Weights weights = {}) {
    std::fill(cost_.begin(), cost_.end(), kInfinity);
    std::fill(settled_.begin(), settled_.end(), false);
    queue_ = Queue();
    if (set_index_.size() != layout_->node_count()) set_index_.assign(layout_->node_count(), 0);
    if (payload_kg_ != payload_kg || weights_ != weights || drive_j_.empty()) {
      // What the engine charges on arrival (SimulationEngine::on_arrive), per state.
      payload_kg_ = payload_kg;
      weights_ = weights;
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
      const double turn_j = std::abs(turn_rad) > 0.0 ? turn_cost(turn_rad) : 0.0;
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

  // What the engine charges on arrival (SimulationEngine::on_arrive), weighted.
  double drive_j(const Arc& arc, bool reverse, double payload_kg) const {
    const double speed_mps = cruise_speed_mps(*motion_, arc, reverse);
    const double j =
        energy_->drive_j(arc.length_m, speed_mps, payload_kg, motion_->acceleration_mps2 > 0.0);
    if (weights_ == Weights{}) return j;
    return weights_.per_j * j + weights_.per_s * drive_duration_s(*motion_, arc.length_m, speed_mps);
  }

  double turn_cost(double turn_rad) const {
    const double j = energy_->turn_j(turn_rad, motion_->max_turn_rate_radps, payload_kg_);
    if (weights_ == Weights{}) return j;
    return weights_.per_j * j + weights_.per_s * turn_duration_s(*motion_, turn_rad);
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
  Weights weights_;
  std::vector<double> drive_j_;          // by state, at payload_kg_
};

inline void add_to_each(std::vector<Pose>& poses, double energy_j) {
  for (Pose& p : poses) p.cost_j += energy_j;
}

inline double cheapest(const std::vector<Pose>& poses) {
  double best = kInfinity;
  for (const Pose& p : poses) best = std::min(best, p.cost_j);
  return best;
}

}  // namespace agvsim::pose_search
