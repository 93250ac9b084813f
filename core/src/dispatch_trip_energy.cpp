#include "dispatch_trip_energy.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace agvsim {

double DispatchTripEnergy::metres_per_rad(double payload_kg) const {
  const double per_m_j = energy_->drive_j(1.0, motion_->max_speed_mps, payload_kg, false);
  const double per_rad_j = energy_->turn_j(1.0, motion_->max_turn_rate_radps, payload_kg);
  return per_m_j > 0.0 ? per_rad_j / per_m_j : 0.0;
}

TurnAwareCostToGo& DispatchTripEnergy::field_for(double payload_kg) {
  auto it = fields_.find(payload_kg);
  if (it == fields_.end()) {
    TurnPenalty penalty;
    penalty.per_rad = metres_per_rad(payload_kg);
    it = fields_.emplace(std::piecewise_construct, std::forward_as_tuple(payload_kg),
                         std::forward_as_tuple(*layout_, penalty))
             .first;
  }
  return it->second;
}

double DispatchTripEnergy::trip_j(NodeIndex at, std::optional<double> heading_rad, NodeIndex goal,
                                  double payload_kg) {
  if (at == goal) return 0.0;
  TurnAwareCostToGo& field = field_for(payload_kg);
  const double per_rad_m = field.penalty().per_rad;
  double best_m = kUnreachable;
  for (const Arc& first : layout_->arcs_from(at)) {
    // Entering `first` along its own heading costs no turn in the field; the
    // engine's own maneuver from the AGV's heading is added instead.
    const double rest_m = field.cost_via(at, first.heading_rad, first, goal);
    if (!std::isfinite(rest_m)) continue;
    double turn_m = 0.0;
    if (heading_rad) {
      if (const auto m = maneuver_to(*layout_, at, *heading_rad, first.to)) turn_m = per_rad_m * std::abs(m->turn_rad);
    }
    best_m = std::min(best_m, turn_m + rest_m);
  }
  if (!std::isfinite(best_m)) return kUnreachable;
  return energy_->drive_j(best_m, motion_->max_speed_mps, payload_kg, motion_->acceleration_mps2 > 0.0);
}

}  // namespace agvsim
