// Private to core: the energy of a trip with its turns, for the `energy`
// dispatcher (docs/dispatch.md). Backed by one turn-aware cost field per
// payload (graph/turn_aware_cost_to_go.hpp: one reverse Dijkstra on the line
// graph per goal, kept), so a dispatch round never searches again for a
// known goal.
//
// Turns are priced in metres of driving: at cruise speed on the energy
// model, driving costs drive_j(1 m) per metre and turning turn_j(1 rad) per
// radian (both linear in the paper and physical presets), so the field's
// penalty is turn_j(1 rad) / drive_j(1 m) metres per radian and a trip of
// cost c metres costs drive_j(c). The first turn is the engine's maneuver
// from the AGV's heading (a reverse start needs none); the field prices the
// rest of the route as driven forward (it has no reverse moves) and ignores
// arc speed limits: a score that ranks trips, not a bound.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/graph/turn_aware_cost_to_go.hpp"

#include <map>
#include <optional>

namespace agvsim {

class DispatchTripEnergy {
 public:
  // Keeps references: layout, motion and energy model must outlive this.
  DispatchTripEnergy(const Layout& layout, const MotionConfig& motion, const EnergyModel& energy)
      : layout_(&layout), motion_(&motion), energy_(&energy) {}

  // Energy from `at` (facing heading_rad; nullopt: any way, no first turn)
  // to `goal` carrying payload_kg, turns included; kUnreachable when there
  // is no route. 0 at the goal itself.
  double trip_j(NodeIndex at, std::optional<double> heading_rad, NodeIndex goal, double payload_kg);

 private:
  TurnAwareCostToGo& field_for(double payload_kg);
  double metres_per_rad(double payload_kg) const;

  const Layout* layout_;
  const MotionConfig* motion_;
  const EnergyModel* energy_;
  std::map<double, TurnAwareCostToGo> fields_;  // by payload
};

}  // namespace agvsim
