// `eco` choosing among a task's candidate endpoints (the paper's six doors)
// by energy: the goal decides most of a leg's energy, so an energy planner
// that drove to whichever door the engine spreads it to would save little.
#include "agvsim/policies/eco_policy.hpp"

#include <algorithm>
#include <numbers>

namespace agvsim {

std::optional<NodeIndex> EcoPolicy::choose_endpoint(const EndpointChoice& choice) {
  if (!config_.choose_endpoints || !energy_ || !planner_ || choice.world == nullptr || choice.candidates.empty()) return std::nullopt;
  const WorldView& world = *choice.world;
  const NodeIndex from = world.agv(choice.agv).node;
  if (from == kNoNode) return std::nullopt;
  const double speed_mps = planner_->motion().max_speed_mps;
  // Each AGV already bound for a candidate holds it for its service and the
  // departure window, turns round (doors are bays: spurs) and drives off and
  // the next one on: a queue this AGV would wait in, at the stationary power.
  const MotionConfig& motion = planner_->motion();
  const double turn_round_s = turn_duration_s(motion, std::numbers::pi);
  std::optional<NodeIndex> best;
  double best_j = kForever_s;
  for (const NodeIndex candidate : choice.candidates) {
    const Route there = routes_.shortest_route(from, candidate);
    if (!there.found()) continue;
    double onward_j = choice.then_to.empty() ? 0.0 : kForever_s;
    for (const NodeIndex next : choice.then_to) {
      const Route onward = routes_.shortest_route(candidate, next);
      if (onward.found()) {
        onward_j = std::min(onward_j, energy_->drive_j(onward.length_m, speed_mps, choice.then_payload_kg, false));
      }
    }
    if (onward_j == kForever_s) continue;
    double spur_s = 0.0;
    for (const Arc& arc : layout_->arcs_from(candidate)) {
      spur_s = std::max(spur_s, drive_duration_s(motion, arc.length_m, cruise_speed_mps(motion, arc, false)));
    }
    const double queue_s = service_s(choice.phase) == kForever_s
                               ? 0.0
                               : service_s(choice.phase) + config_.departure_window_s + turn_round_s + 2 * spur_s;
    std::size_t bound_there = 0;
    for (std::size_t i = 0; i < world.agv_count(); ++i) {
      if (i != choice.agv && world.agv(i).goal == candidate) ++bound_there;
    }
    // The same objective as the plans: the time weight prices the lead time
    // (the drive there and the queue) as well.
    const double queue_total_s = queue_s * static_cast<double>(bound_there);
    const double cost_j = energy_->drive_j(there.length_m, speed_mps, choice.payload_kg, false) + onward_j +
                          energy_->stationary_j(queue_total_s) +
                          config_.time_weight_j_per_s * (there.length_m / speed_mps + queue_total_s);
    if (cost_j < best_j) {
      best_j = cost_j;
      best = candidate;
    }
  }
  return best;
}

}  // namespace agvsim
