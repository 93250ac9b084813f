// A lower bound on the fleet's energy under fixed assignment that also
// counts the standing that shared service nodes force: the tight bound
// (turn_aware_lower_bound.hpp) knows each AGV alone, so thirty AGVs that all
// load at the paper's doors at once cost it no more than thirty runs of one.
//
// Why it is a bound. An AGV draws the stationary power P_rest whenever it is
// not moving, from the start until it is parked for good after its last
// task (finished_s; a flat battery is the one exception, and a run with one
// does not complete). So its energy is
//   E_i = sum over its maneuvers of (turn_j + drive_j - P_rest * seconds) + P_rest * F_i
// with F_i the time it first parks for good. Each term of the sum is >= 0
// (moving never draws less than standing: checked, else this bound is the
// tight one), so the sum is at least the cheapest pose walk through its
// tasks under those weights, W_i(d), when its service at a shared node set
// is done at node d. F_i >= S_i + s_i + Q_i(d): the service's start, its
// duration, and the least time from d to the end of the chain. S_i >=
// R_i(d), the earliest it can reach d (releases respected). A node holds one
// AGV, so services at d do not overlap: the k-th there starts no earlier
// than k - 1 services after the first arrival any of them can make. Every
// execution thus gives each AGV of a group (the AGVs whose first shared
// service names the same node set) its own slot (d, k) at no less than
//   c(i, d, k) = W_i(d) + P_rest * (max(R_i(d), min_j R_j(d) + (k - 1) * s_min) + s_i + Q_i(d)),
// and the cheapest assignment of AGVs to slots (core/assignment.hpp) is a
// bound on the group's energy. Groups are bounded apart (ignoring what they
// share only loosens the bound), each by the larger of that and the sum of
// its members' tight terms; AGVs in no group count their tight term.
//
// Limits: with acceleration the engine's drive time and the energy it books
// are not tied as above, so the bound is the tight one there; a group whose
// slot table would pass max_slot_entries (n AGVs x |set| nodes x n
// positions) counts its tight terms only. Dynamic dispatch has no fixed
// chains: not covered.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace agvsim {

struct CapacityBoundConfig {
  // Above this many (AGV, node, position) entries a group counts its tight
  // terms only: the assignment's cost grows with their square.
  std::size_t max_slot_entries = 2'000'000;
};

// Same arguments and refusals as turn_aware_energy_lower_bound_j; >= it.
// `tight_j`: that bound when the caller has it already (else searched for).
double capacity_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                     const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                                     const EnergyModel& energy, const CapacityBoundConfig& config = {},
                                     std::optional<double> tight_j = std::nullopt, ChainEnd end = ChainEnd::home);

}  // namespace agvsim
