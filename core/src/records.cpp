#include "agvsim/core/records.hpp"
#include "agvsim/core/trace.hpp"

#include <numeric>

namespace agvsim {

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::completed: return "completed";
    case RunStatus::unresolvable_deadlock: return "unresolvable_deadlock";
    case RunStatus::stalled: return "stalled";
    case RunStatus::sim_time_limit: return "sim_time_limit";
    case RunStatus::wall_time_limit: return "wall_time_limit";
    case RunStatus::shift_end: return "shift_end";
    case RunStatus::gridlock: return "gridlock";
  }
  return "?";
}

std::string_view to_string(ConflictKind kind) {
  switch (kind) {
    case ConflictKind::vertex: return "vertex";
    case ConflictKind::head_on: return "head_on";
    case ConflictKind::following: return "following";
  }
  return "?";
}

std::string_view to_string(TaskPhase phase) {
  switch (phase) {
    case TaskPhase::idle: return "idle";
    case TaskPhase::to_load: return "to_load";
    case TaskPhase::loaded: return "loaded";
    case TaskPhase::returning: return "returning";
  }
  return "?";
}

std::string_view to_string(AgvState state) {
  switch (state) {
    case AgvState::moving: return "moving";
    case AgvState::loaded: return "loaded";
    case AgvState::servicing: return "servicing";
    case AgvState::blocked: return "blocked";
    case AgvState::halted: return "halted";
    case AgvState::idle: return "idle";
    case AgvState::parked: return "parked";
    case AgvState::charging: return "charging";
    case AgvState::broken: return "broken";
    case AgvState::flat: return "flat";
  }
  return "?";
}

std::string_view to_string(TraceKind kind) {
  switch (kind) {
    case TraceKind::place: return "place";
    case TraceKind::depart: return "depart";
    case TraceKind::arrive: return "arrive";
    case TraceKind::turn: return "turn";
    case TraceKind::wait_begin: return "wait_begin";
    case TraceKind::wait_end: return "wait_end";
    case TraceKind::halt: return "halt";
    case TraceKind::load_begin: return "load_begin";
    case TraceKind::load_end: return "load_end";
    case TraceKind::unload_begin: return "unload_begin";
    case TraceKind::unload_end: return "unload_end";
    case TraceKind::park: return "park";
    case TraceKind::task_release: return "task_release";
    case TraceKind::dispatch: return "dispatch";
    case TraceKind::order_refused: return "order_refused";
    case TraceKind::charge_begin: return "charge_begin";
    case TraceKind::charge_end: return "charge_end";
    case TraceKind::breakdown: return "breakdown";
    case TraceKind::repaired: return "repaired";
    case TraceKind::flat_battery: return "flat_battery";
    case TraceKind::gridlock: return "gridlock";
  }
  return "?";
}

std::size_t RunResult::conflict_count() const {
  return std::accumulate(conflicts_by_kind.begin(), conflicts_by_kind.end(), std::size_t{0});
}

}  // namespace agvsim
