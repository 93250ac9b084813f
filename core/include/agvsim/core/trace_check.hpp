// The independent feasibility checker: replays a run's trace and proves that
// no two AGVs ever stood on the same node, nor drove a one-lane aisle in
// opposite directions, at overlapping times. It shares no code with the
// safety layer on purpose; the program and every policy test run it.
#pragma once

#include "agvsim/core/trace.hpp"
#include "agvsim/graph/layout.hpp"

#include <string>
#include <vector>

namespace agvsim {

struct TraceViolation {
  double time_s = 0.0;
  std::size_t agv_a = 0;
  std::size_t agv_b = 0;
  std::string what;  // e.g. "AGV 1 and AGV 2 both at node C12"
};

// Empty when the trace is feasible. Also reports an AGV that departs from a
// node it is not at, or arrives somewhere it did not drive to.
std::vector<TraceViolation> validate(const Layout& layout, const std::vector<TraceEvent>& trace);

}  // namespace agvsim
