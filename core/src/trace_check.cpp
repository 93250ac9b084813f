#include "agvsim/core/trace_check.hpp"

#include "trace_check_findings.hpp"
#include "trace_check_occupancy.hpp"
#include "trace_check_zones.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <limits>
#include <numeric>
#include <utility>

namespace agvsim {

using trace_check::Finding;
using trace_check::FindingKind;
using trace_check::Findings;

struct TraceChecker::Sweep {
  Sweep(const Layout& layout, const std::vector<TrafficZone>& zones) : occupancy(layout), zones(layout, zones) {}

  void end_instant() {
    occupancy.end_instant(findings);
    zones.end_instant(findings);
  }

  trace_check::OccupancySweep occupancy;
  trace_check::ZoneSweep zones;
  Findings findings;
  double instant_s = -std::numeric_limits<double>::infinity();
  std::uint64_t events = 0;
  bool finished = false;
};

TraceChecker::TraceChecker(const Layout& layout, const std::vector<TrafficZone>& zones)
    : sweep_(std::make_unique<Sweep>(layout, zones)) {}

TraceChecker::~TraceChecker() = default;

std::size_t TraceChecker::events_seen() const { return sweep_->events; }

void TraceChecker::on_trace(const TraceEvent& e) {
  Sweep& s = *sweep_;
  assert(!s.finished && "no events after finish()");
  const std::uint64_t seq = s.events++;
  if (e.kind != TraceKind::place && e.kind != TraceKind::depart && e.kind != TraceKind::arrive) return;
  if (e.time_s != s.instant_s) {
    if (e.time_s < s.instant_s) {
      // Read as part of the current instant; the proof no longer holds, so say so.
      s.findings.push_back({{e.time_s, e.agv, e.agv,
                             fmt::format("AGV {}'s {} at {:.3f} s comes after an event at {:.3f} s: the trace is "
                                         "out of time order",
                                         e.agv + 1, to_string(e.kind), e.time_s, s.instant_s)},
                            FindingKind::inconsistency, 0});
    } else {
      s.end_instant();
      s.instant_s = e.time_s;
    }
  }
  switch (e.kind) {
    case TraceKind::place:
      s.occupancy.on_place(e, seq, s.findings);
      s.zones.on_move(e, 0, seq);
      break;
    case TraceKind::depart:
      s.occupancy.on_depart(e, seq, s.findings);
      s.zones.on_move(e, s.occupancy.direction(e), seq);
      break;
    default:
      s.occupancy.on_arrive(e, seq, s.findings);
      s.zones.on_move(e, 0, seq);
      break;
  }
}

std::vector<TraceViolation> TraceChecker::finish() {
  Sweep& s = *sweep_;
  assert(!s.finished && "finish() once");
  s.finished = true;
  s.end_instant();
  s.occupancy.end_trace(s.findings);
  return trace_check::ranked_violations(std::move(s.findings));
}

std::vector<TraceViolation> trace_check::ranked_violations(Findings findings) {
  std::stable_sort(findings.begin(), findings.end(), [](const Finding& a, const Finding& b) {
    if (a.violation.time_s != b.violation.time_s) return a.violation.time_s < b.violation.time_s;
    if (a.kind != b.kind) return a.kind < b.kind;
    return a.place < b.place;
  });
  std::vector<TraceViolation> out;
  out.reserve(findings.size());
  for (Finding& f : findings) out.push_back(std::move(f.violation));
  return out;
}

std::vector<TraceViolation> validate(const Layout& layout, const std::vector<TraceEvent>& trace,
                                     const std::vector<TrafficZone>& zones) {
  TraceChecker checker(layout, zones);
  const auto earlier = [](const TraceEvent& a, const TraceEvent& b) { return a.time_s < b.time_s; };
  if (std::is_sorted(trace.begin(), trace.end(), earlier)) {
    for (const TraceEvent& e : trace) checker.on_trace(e);
    return checker.finish();
  }
  // Hand-made traces list an AGV's events together; the engine's never come out of order.
  std::vector<std::size_t> order(trace.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return earlier(trace[a], trace[b]); });
  for (std::size_t k : order) checker.on_trace(trace[k]);
  return checker.finish();
}

std::vector<TraceViolation> validate(const Layout& layout, const std::vector<TraceEvent>& trace) {
  return validate(layout, trace, {});
}

}  // namespace agvsim
