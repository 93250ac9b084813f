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
#include "agvsim/core/records.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace agvsim {

// Where an AGV's chain of fixed tasks ends: back at its park spot (the
// paper; SimulationConfig::idle = home), or at its last unload (any other
// idle rule: whatever it drives afterwards is >= 0 and left out).
enum class ChainEnd : std::uint8_t { home, last_unload };

// homes[i] is AGV i's park spot; tasks without a fixed AGV go to AGV index % fleet.
// Throws std::invalid_argument naming the task (or AGV) when no route exists:
// such a scenario can never complete.
double energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                            const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                            const EnergyModel& energy, ChainEnd end = ChainEnd::home);
// With dynamic dispatch nobody knows in advance which AGV drives which empty
// leg, so the bound counts only what every order costs whoever serves it:
// its cheapest loaded leg and its loading and unloading. Throws like the above.
double order_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                  const MotionConfig& motion, const EnergyModel& energy);

// Throws exactly what the bound of `fixed_agvs` dispatch (energy_lower_bound_j,
// else order_energy_lower_bound_j) would throw, without computing it: the
// engine refuses a task no route serves before the run, and computes the
// bound itself only when the run ends.
void check_tasks_reachable(const Layout& layout, const std::vector<Task>& tasks,
                           const std::vector<NodeIndex>& homes, bool fixed_agvs);

// A run cut short (gridlock, a time limit, a shift's end with orders open)
// spent less energy for less work: held against the bound of every task its
// ratio fell below 1, which no policy can reach. Its energy is compared with
// the bound of the work it did instead, built from its task records: each
// completed order's loaded leg between the nodes it was actually loaded and
// unloaded at, its loading and unloading, and the loading of an order loaded
// but not delivered. With `empty_legs` (fixed dispatch, as the bound of
// every task counts them) each AGV's empty legs too: from its park spot to
// its first load, and from each unload to its next load, in the order it
// loaded them. The return to the park spot is left out (the run may have
// ended before it), which keeps it a bound.
double energy_lower_bound_done_j(const Layout& layout, const std::vector<Task>& tasks, const RunResult& result,
                                 const MotionConfig& motion, const EnergyModel& energy, bool empty_legs);

// What a run's energy is held against.
enum class BoundBasis : std::uint8_t {
  every_task,      // the run finished: RunResult::energy_lower_bound_j
  work_done,       // it did not: energy_lower_bound_done_j
  not_comparable,  // it did not and no bound of its work is known
};

struct LowerBoundComparison {
  BoundBasis basis = BoundBasis::not_comparable;
  double bound_j = 0.0;         // the bound of `basis` (0 when not comparable)
  std::optional<double> ratio;  // total energy / bound_j, never below 1; none when not comparable
};

// A run finished when its status is completed and it unloaded every task
// (a refused order is in the bound of every task but was never driven).
// Otherwise `work_done_bound_j` is the bound, and without one the run is not
// comparable. A bound of 0 (nothing done) or above the energy spent gives no
// ratio: "not comparable" is printed and NULL stored rather than a ratio < 1.
LowerBoundComparison compare_with_lower_bound(const RunResult& result, std::size_t task_count,
                                              std::optional<double> work_done_bound_j);
// The same, computing the bound of the work done when the run did not
// finish, with empty legs when its dispatcher (RunResult::dispatcher) keeps
// orders on their fixed AGV.
LowerBoundComparison compare_with_lower_bound(const Layout& layout, const std::vector<Task>& tasks,
                                              const RunResult& result, const MotionConfig& motion,
                                              const EnergyModel& energy);

}  // namespace agvsim
