// The independent feasibility checker: replays a run's trace and proves that
// no two AGVs ever stood on the same node, nor drove a one-lane aisle in
// opposite directions, at overlapping times. It shares no code with the
// safety layer on purpose; the program and every policy test run it.
//
// It reads the trace once, in time order, as a sweep over the stays' ends
// (Shamos & Hoey 1976, "Geometric intersection problems", FOCS: intervals
// overlap exactly when one begins while the other is open), keeping only who
// stands on each node and who drives each one-lane aisle now. So it checks a
// run as the engine emits it (TraceChecker is an observer), without the
// trace being recorded, in time linear in the trace.
#pragma once

#include "agvsim/core/trace.hpp"
#include "agvsim/core/traffic_zone.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace agvsim {

struct TraceViolation {
  double time_s = 0.0;
  std::size_t agv_a = 0;
  std::size_t agv_b = 0;
  std::string what;  // e.g. "AGV 1 and AGV 2 both at node C12"
};

// Checks a trace event by event: add it to a Simulation as an observer (or
// feed it on_trace() yourself), then call finish(). Events must come in time
// order, as the engine emits them; one out of order is reported as a
// violation. Two stays that only touch (one leaves as the other arrives, in
// either order within one instant) are fine. An AGV standing or driving when
// the trace ends stays there for ever. Keeps `layout` by reference.
class TraceChecker final : public SimulationObserver {
 public:
  explicit TraceChecker(const Layout& layout, const std::vector<TrafficZone>& zones = {});
  ~TraceChecker() override;
  TraceChecker(const TraceChecker&) = delete;
  TraceChecker& operator=(const TraceChecker&) = delete;

  void on_trace(const TraceEvent& e) override;
  // Ends the trace and returns every violation found, by time. Call once.
  std::vector<TraceViolation> finish();
  // Every event seen, of every kind.
  std::size_t events_seen() const;

 private:
  struct Sweep;
  std::unique_ptr<Sweep> sweep_;
};

// Empty when the trace is feasible. Also reports an AGV that departs from a
// node it is not at, or arrives somewhere it did not drive to. The events are
// read in time order; a trace out of order is read sorted, stably, so that
// each AGV's own events keep their order.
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
