// The engine's signals (after SimGrid's): observers subscribe to what happens,
// so the engine never knows about SQLite, reports or tests.
#pragma once

#include "agvsim/core/records.hpp"

#include <cstdint>
#include <string_view>
#include <vector>

namespace agvsim {

enum class TraceKind : std::uint8_t {
  place,         // AGV put at a node at the start
  depart,        // leaves node for to_node over aisle (holds both until the origin clears)
  arrive,        // reaches node
  turn,          // starts turning on the spot at node (value = signed angle, rad)
  wait_begin,    // refused by the safety layer, waiting at node for to_node
  wait_end,
  halt,          // policy halt or invalid move (value = duration, s)
  load_begin,
  load_end,
  unload_begin,
  unload_end,
  park,          // back at its park spot with no more work
  task_release,  // value = task index
  dispatch,      // the AGV takes an order (value = task index)
  order_refused, // value = task index (rack stock)
  charge_begin,  // plugged in at node (a charger); value = state of charge
  charge_end,    // value = state of charge
  breakdown,     // failed at node
  repaired,      // repaired at node
  flat_battery,  // battery empty at node: stopped for good
  gridlock,      // the progress watchdog fired: this AGV, at node, has work and got nowhere
};
std::string_view to_string(TraceKind kind);

struct TraceEvent {
  double time_s = 0.0;
  TraceKind kind = TraceKind::place;
  std::size_t agv = 0;
  NodeIndex node = kNoNode;
  NodeIndex to_node = kNoNode;
  AisleIndex aisle = kNoAisle;
  double value = 0.0;
};

// How far a run has come, for progress displays.
struct RunProgress {
  double now_s = 0.0;
  double end_s = 0.0;  // the shift's end or the simulated-time limit
  std::size_t orders_done = 0;  // completed or refused
  std::size_t orders = 0;
};

class SimulationObserver {
 public:
  virtual ~SimulationObserver() = default;
  virtual void on_trace(const TraceEvent&) {}
  // Every SimulationConfig::sample_interval_s of simulated time.
  virtual void on_progress(const RunProgress&) {}
  virtual void on_conflict(const ConflictRecord&) {}
  virtual void on_deadlock(const DeadlockRecord&) {}
};

// Keeps every trace event; tests and the checker read it.
class TraceRecorder final : public SimulationObserver {
 public:
  void on_trace(const TraceEvent& e) override { events.push_back(e); }
  std::vector<TraceEvent> events;
};

}  // namespace agvsim
