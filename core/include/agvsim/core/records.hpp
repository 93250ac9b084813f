// What a run produces: plain records the recorders (SQLite, reports) consume.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

enum class RunStatus : std::uint8_t {
  completed,             // every task done and every AGV back at its park spot
  unresolvable_deadlock, // a wait-for cycle no AGV could back out of
  stalled,               // nothing left to happen but tasks remain (a policy that never moves)
  sim_time_limit,
  wall_time_limit,
};
std::string_view to_string(RunStatus status);

enum class ConflictKind : std::uint8_t { vertex, head_on, following };
inline constexpr int kConflictKindCount = 3;
std::string_view to_string(ConflictKind kind);

// Task phase of an AGV, for energy accounting (the issue: to load, loaded, returning).
enum class TaskPhase : std::uint8_t { idle, to_load, loaded, returning };
inline constexpr int kTaskPhaseCount = 4;
std::string_view to_string(TaskPhase phase);

struct TaskRecord {
  std::size_t task = 0;  // index into the task list
  std::optional<std::size_t> agv;
  NodeIndex load_node = kNoNode;
  NodeIndex unload_node = kNoNode;
  double release_s = 0.0;
  std::optional<double> start_s;     // dispatched to an AGV
  std::optional<double> pickup_s;    // loading finished
  std::optional<double> complete_s;  // unloading finished
  double distance_m = 0.0;
  double energy_j = 0.0;
  double wait_s = 0.0;  // blocked by other AGVs while serving this task
};

struct AgvRecord {
  NodeIndex home_node = kNoNode;
  double distance_m = 0.0;
  double energy_j = 0.0;
  std::array<double, kTaskPhaseCount> energy_by_phase_j{};
  double moving_s = 0.0;   // driving or turning
  double wait_s = 0.0;     // refused by the safety layer, waiting for a release
  double halt_s = 0.0;     // halted by its policy or after an invalid move
  double service_s = 0.0;  // loading and unloading
  double idle_s = 0.0;     // parked without a task
  std::size_t tasks_done = 0;
  std::size_t decisions = 0;
  std::size_t invalid_moves = 0;
  std::size_t refused_moves = 0;
  std::optional<double> finished_s;  // parked after its last task
};

struct ConflictRecord {
  double time_s = 0.0;
  ConflictKind kind = ConflictKind::vertex;
  std::size_t agv = 0;
  std::size_t blocker = 0;
  NodeIndex node = kNoNode;     // the node the AGV wanted to enter
  AisleIndex aisle = kNoAisle;  // the aisle it wanted to drive
  double duration_s = 0.0;      // how long it waited because of it
};

struct DeadlockRecord {
  double time_s = 0.0;
  std::vector<std::size_t> agvs;  // the wait-for cycle, in order
  NodeIndex node = kNoNode;       // where the first AGV of the cycle stands
  std::optional<double> resolved_s;
  std::optional<std::size_t> mover;  // the AGV that backed off
  std::string resolution;            // e.g. "back-off to halt B12", "none"
};

struct RunResult {
  RunStatus status = RunStatus::completed;
  double makespan_s = 0.0;   // last task completion
  double end_s = 0.0;        // last event
  double total_energy_j = 0.0;
  double energy_lower_bound_j = 0.0;
  std::size_t tasks_completed = 0;
  std::array<std::size_t, kConflictKindCount> conflicts_by_kind{};
  double wait_s = 0.0;
  std::uint64_t events = 0;
  double wall_s = 0.0;
  std::vector<TaskRecord> tasks;
  std::vector<AgvRecord> agvs;
  std::vector<ConflictRecord> conflicts;
  std::vector<DeadlockRecord> deadlocks;
  std::size_t conflict_count() const;
};

}  // namespace agvsim
