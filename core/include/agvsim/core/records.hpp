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
  shift_end,             // the shift's clock ran out with orders still open (a normal end)
  gridlock,              // the progress watchdog fired and the resolver could not free the fleet
};
std::string_view to_string(RunStatus status);

enum class ConflictKind : std::uint8_t { vertex, head_on, following };
inline constexpr int kConflictKindCount = 3;
std::string_view to_string(ConflictKind kind);

// Task phase of an AGV, for energy accounting (the issue: to load, loaded, returning).
enum class TaskPhase : std::uint8_t { idle, to_load, loaded, returning };
inline constexpr int kTaskPhaseCount = 4;
std::string_view to_string(TaskPhase phase);

// What an AGV is doing, for utilisation: every second of a run falls in
// exactly one state.
enum class AgvState : std::uint8_t {
  moving,     // driving or turning without goods
  loaded,     // driving or turning with goods
  servicing,  // loading or unloading
  blocked,    // refused by the safety layer, waiting for another AGV
  halted,     // stopped by its policy (or after an invalid move) on the way somewhere
  idle,       // nothing to do, standing somewhere other than a park spot
  parked,     // nothing to do, at a park spot
  charging,   // on a charger
  broken,     // failed: waiting for a technician or being repaired
  flat,       // battery empty: stopped for good
};
inline constexpr int kAgvStateCount = 10;
std::string_view to_string(AgvState state);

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
  // Where the order's lead time (release -> complete) went: dispatch_wait +
  // travel_empty + travel_loaded + wait + service + other sum to it for a
  // completed order (door_wait is a share of wait_s, not a part of its own),
  // and to end_s - release_s for one still open at the end.
  double dispatch_wait_s = 0.0;  // released, not yet given to an AGV
  double travel_empty_s = 0.0;   // driving and turning to the pickup
  double travel_loaded_s = 0.0;  // driving and turning with the goods
  double door_wait_s = 0.0;      // the part of wait_s spent waiting to enter a door endpoint
  double service_s = 0.0;        // loading and unloading
  double other_s = 0.0;          // halts, breakdowns and repair detours
  std::optional<std::string> refused;  // why the order was not run (rack stock)
};

struct AgvRecord {
  NodeIndex home_node = kNoNode;
  double distance_m = 0.0;
  double energy_j = 0.0;
  std::array<double, kTaskPhaseCount> energy_by_phase_j{};
  double moving_s = 0.0;   // driving or turning
  double wait_s = 0.0;     // refused by the safety layer, waiting for a release
  double halt_s = 0.0;     // halted by its policy or after an invalid move (not broken)
  double broken_s = 0.0;   // from a breakdown to the end of its repair
  double service_s = 0.0;  // loading and unloading
  double idle_s = 0.0;     // parked without a task
  std::size_t tasks_done = 0;
  std::size_t decisions = 0;
  std::size_t invalid_moves = 0;
  std::size_t refused_moves = 0;
  std::optional<double> finished_s;  // parked after its last task
  std::array<double, kAgvStateCount> state_s{};  // seconds per AgvState; sums to the run's end_s
  double final_soc = 1.0;
  std::size_t charges = 0;
  std::size_t breakdowns = 0;
};

// One visit to a charger (queue_s is the wait for a free charger before it).
struct ChargeRecord {
  std::size_t agv = 0;
  NodeIndex charger = kNoNode;
  double requested_s = 0.0;  // the AGV asked for a charger
  std::optional<double> start_s;  // plugged in
  std::optional<double> end_s;    // charged to target
  double soc_start = 0.0;  // when plugged in (never plugged in: at the end of the run)
  double soc_end = 0.0;    // when charged to target, or at the end of the run
};

struct BreakdownRecord {
  std::size_t agv = 0;
  double time_s = 0.0;
  NodeIndex node = kNoNode;         // where it stopped
  NodeIndex repair_node = kNoNode;  // where it was repaired (kNoNode: in place)
  std::optional<double> repaired_s;
};

// An AGV whose battery ran empty: it stopped at `node` for the rest of the run.
struct FlatBatteryRecord {
  std::size_t agv = 0;
  double time_s = 0.0;
  NodeIndex node = kNoNode;
  std::optional<std::size_t> order;  // the order it was serving
};

// Sampled every SimulationConfig::sample_interval_s.
struct FleetSample {
  double time_s = 0.0;
  std::vector<double> soc;       // per AGV, 0..1
  std::size_t charger_queue = 0;  // AGVs waiting for a free charger
  std::size_t chargers_busy = 0;
};

// A rack slot's fill changed (one row per change, plus the initial fill at time 0).
struct RackFillRecord {
  double time_s = 0.0;
  NodeIndex node = kNoNode;
  int fill = 0;
};

struct ConflictRecord {
  double time_s = 0.0;
  ConflictKind kind = ConflictKind::vertex;
  std::size_t agv = 0;
  std::size_t blocker = 0;
  NodeIndex node = kNoNode;     // the node the AGV wanted to enter
  AisleIndex aisle = kNoAisle;  // the aisle it wanted to drive
  double duration_s = 0.0;      // how long it waited because of it (an open wait: up to end_s)
};

struct DeadlockRecord {
  double time_s = 0.0;
  std::vector<std::size_t> agvs;  // the wait-for cycle, in order
  NodeIndex node = kNoNode;       // where the first AGV of the cycle stands
  std::optional<double> resolved_s;
  std::optional<std::size_t> mover;  // the AGV that backed off
  std::string resolution;            // e.g. "back-off to halt B12", "none"
};

// The progress watchdog fired: for SimulationConfig::watchdog_s no AGV
// reached the goal of an errand or finished a service (and none was charging
// or being repaired) while work was pending. In a shift the resolver then
// tries to free the fleet; `freed_s` is when progress resumed, and a gridlock
// that is never freed ends the run with RunStatus::gridlock.
struct GridlockRecord {
  double time_s = 0.0;             // when the watchdog fired
  double since_s = 0.0;            // the last progress before it
  std::vector<std::size_t> agvs;   // AGVs with work that stood still (waiting or halted)
  std::vector<NodeIndex> nodes;    // where each of them stood, parallel to agvs
  std::size_t orders_affected = 0; // orders assigned to those AGVs or waiting for an AGV
  std::optional<double> freed_s;   // progress resumed
};

struct RunResult {
  RunStatus status = RunStatus::completed;
  double makespan_s = 0.0;   // last task completion; 0 when none (the store writes NULL then)
  double end_s = 0.0;        // last event
  double total_energy_j = 0.0;
  double energy_lower_bound_j = 0.0;
  // The turn-aware bound (core/turn_aware_lower_bound.hpp), of the same
  // work as energy_lower_bound_j; nullopt where not computed.
  std::optional<double> energy_lower_bound_tight_j;
  // The tight bound with the standing that shared service nodes force
  // (core/capacity_lower_bound.hpp); fixed assignment only, else nullopt.
  std::optional<double> energy_lower_bound_capacity_j;
  std::size_t tasks_completed = 0;
  std::array<std::size_t, kConflictKindCount> conflicts_by_kind{};
  double wait_s = 0.0;  // sum of the conflicts' durations = sum of the AGVs' wait_s
  std::uint64_t events = 0;
  double wall_s = 0.0;
  std::vector<TaskRecord> tasks;
  std::vector<AgvRecord> agvs;
  std::vector<ConflictRecord> conflicts;
  std::vector<DeadlockRecord> deadlocks;
  std::vector<GridlockRecord> gridlocks;
  // Shifts (empty for the paper's single wave unless batteries or stock act).
  std::string dispatcher;           // name of the dispatcher used
  std::optional<double> shift_s;    // the shift's length, when one was set
  std::size_t orders_refused = 0;
  std::vector<ChargeRecord> charges;
  std::vector<BreakdownRecord> breakdowns;
  std::vector<FlatBatteryRecord> flat_batteries;
  std::vector<FleetSample> samples;
  std::vector<RackFillRecord> rack_fill;
  std::size_t conflict_count() const;
};

}  // namespace agvsim
