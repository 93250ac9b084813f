// The independent feasibility checker: replays a run's trace and proves that
// no two AGVs ever stood on the same node, nor drove a one-lane aisle in
// opposite directions, at overlapping times. It shares no code with the
// safety layer on purpose; the program and every policy test run it.
#pragma once

#include "agvsim/core/trace.hpp"
#include "agvsim/core/traffic_zone.hpp"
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
// The same, and the traffic zones' rules: no AGV drives into a
// single_vehicle zone while another is inside, nor into a same_direction
// zone by another way (aisle and direction) than one inside entered by. Here
// an AGV is inside from its departure onto a zone's node or aisle until it
// stands on none: a little less than the safety layer counts (it also keeps
// the node just left until the AGV has cleared it), never more. AGVs placed
// inside at the start are inside but entered by no way.
std::vector<TraceViolation> validate(const Layout& layout, const std::vector<TraceEvent>& trace,
                                     const std::vector<TrafficZone>& zones);

}  // namespace agvsim
