// The tight energy lower bound: energy_lower_bound_j (lower_bound.hpp) with
// the turns in it. Per AGV, its tasks in release order, as that bound: home
// -> load -> unload -> (next load ...) -> home, plus the standing energy of
// loading and unloading. Each leg is the cheapest walk in the engine's own
// motion: a search over poses (the node an AGV stands at and its heading),
// where driving arc e from heading h is the maneuver the engine makes
// (maneuver_to: turn on the spot, then forward, or reverse when e lies
// behind), costing EnergyModel::turn_j of that turn plus drive_j of e at the
// speed the engine drives it (forward or reverse cruise speed), with the
// payload the AGV carries on that leg. A leg starts from the pose the last
// one ended in (the first from the park spot facing out, start_heading_rad,
// as the engine places it), so the turn at the start of a leg is counted; a
// leg may end at any heading (the engine requires none at a load, unload or
// park node), and the next leg pays for the heading it arrived with.
//
// Why it is a bound (<= the energy of every execution that completes the
// tasks under fixed assignment): an execution moves an AGV only by
// maneuvers the engine resolves with maneuver_to / resolve_action (both make
// the same maneuver for an arc and a heading), each charged exactly
// turn_j + drive_j as here; so each AGV's moves form a walk over poses
// through its tasks' load and unload nodes in order, and this search finds
// the cheapest such walk. Everything else an execution spends is >= 0 and
// left out: standing while waiting, halting, charging, parked (stationary_j),
// detours and back-offs (more walk), breakdowns. Acceleration adds nothing
// beyond the bound either: drive_j with accelerate = acceleration_mps2 > 0
// is what the engine charges per arc, and the bound charges the same. The
// tasks' order is the one energy_lower_bound_j assumes (release order per
// AGV). Where a task names several candidate nodes, the cheapest counts.
//
// With dynamic dispatch nobody knows who serves an order or from which
// heading, so the order bound counts each order's loaded leg from a free
// heading at its load node (no turn at the start: any AGV may have arrived
// facing the right way, forward or reverse), the turns inside the leg, and
// its loading and unloading: >= order_energy_lower_bound_j, <= any serving.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <vector>

namespace agvsim {

// The heading the engine gives an AGV placed on its park spot: facing the
// spot's first way out (park spots are spurs: leaving needs no turn), 0 rad
// for a node without arcs.
double start_heading_rad(const Layout& layout, NodeIndex home);

// homes[i] is AGV i's park spot; tasks without a fixed AGV go to AGV index % fleet.
// Throws std::invalid_argument naming the task (or AGV) when no route exists.
double turn_aware_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                       const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                                       const EnergyModel& energy, ChainEnd end = ChainEnd::home);
// Dynamic dispatch: every order's loaded leg with its turns, from a free
// heading, plus loading and unloading. Throws like the above.
double turn_aware_order_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                             const MotionConfig& motion, const EnergyModel& energy);

}  // namespace agvsim
