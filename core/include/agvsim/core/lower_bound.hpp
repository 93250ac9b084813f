// The energy yardstick: what the tasks would cost if every AGV drove its own
// cheapest route with no other AGV in the way. No policy can beat it, so the
// ratio total_energy / lower bound is the price of conflicts and detours.
//
// Per AGV, its tasks in release order: home -> load -> unload -> (next load
// ...) -> home, each leg the energy-cheapest route (with the payload carried on
// it), plus the energy of standing still while loading and unloading. Turns
// are left out, which keeps it a bound (a turn never costs less than zero).
// Where a task names several candidate nodes (an alias such as "Door"), the
// cheapest combination counts.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <vector>

namespace agvsim {

// homes[i] is AGV i's park spot; tasks without a fixed AGV go to AGV index % fleet.
// Throws std::invalid_argument naming the task (or AGV) when no route exists:
// such a scenario can never complete.
double energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                            const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                            const EnergyModel& energy);
// With dynamic dispatch nobody knows in advance which AGV drives which empty
// leg, so the bound counts only what every order costs whoever serves it:
// its cheapest loaded leg and its loading and unloading. Throws like the above.
double order_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                  const MotionConfig& motion, const EnergyModel& energy);

}  // namespace agvsim
