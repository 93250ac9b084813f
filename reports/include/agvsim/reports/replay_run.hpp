// What the replay page shows of one stored run, read from the results store:
// the trace, the tasks and AGVs' totals, the conflicts, the gridlocks. Plain data, so the
// page can be built (and tested) without a database.
#pragma once

#include "agvsim/io/result_store.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace agvsim {

// One row of the events table; nodes as the layout's ids ("" when none).
struct ReplayEvent {
  double time_s = 0.0;
  std::string kind;  // "depart", "arrive", ... as the events table writes it
  std::size_t agv = 0;  // 1-based
  std::string node;
  std::string to_node;
  double value = 0.0;
};

struct ReplayTask {
  std::string id;
  std::optional<std::size_t> agv;  // 1-based; none when never dispatched
  std::optional<double> start_s;
  std::optional<double> complete_s;
  double energy_j = 0.0;
};

struct ReplayAgv {
  std::size_t agv = 0;  // 1-based
  std::string home_node;
  double energy_j = 0.0;
  std::optional<double> finished_s;  // parked after its last task
};

struct ReplayConflict {
  double time_s = 0.0;
  std::string kind;  // vertex | head_on | following
  std::size_t agv = 0;
  std::size_t blocker = 0;
  std::string node;
  double duration_s = 0.0;
};

// A gridlock episode (the store's gridlocks and gridlock_agvs): the page
// marks its time range and its AGVs.
struct ReplayGridlock {
  double time_s = 0.0;   // when the watchdog fired
  double since_s = 0.0;  // the last progress: the fleet stood still from here
  std::optional<double> freed_s;  // none: never freed, the run ended gridlocked
  std::size_t orders_affected = 0;
  std::vector<std::size_t> agvs;   // 1-based
  std::vector<std::string> nodes;  // node ids, parallel to agvs
};

struct ReplayRun {
  std::int64_t run_id = 0;
  std::string policy;
  std::string layout;  // runs.layout: the path as simulate was given it
  std::string status;
  double end_s = 0.0;
  double makespan_s = 0.0;
  double total_energy_j = 0.0;
  std::vector<ReplayAgv> agvs;
  std::vector<ReplayTask> tasks;
  std::vector<ReplayEvent> events;  // in seq order
  std::vector<ReplayConflict> conflicts;
  std::vector<ReplayGridlock> gridlocks;  // in time order
};

// Reads run `run_id`. Throws std::runtime_error when the store has no such
// run, or when the run was stored without its trace (the message says to
// re-run simulate with --trace).
ReplayRun read_replay_run(const ResultStore& store, std::int64_t run_id);

// Energy the page counts as spent by time t: `joules` spread evenly over
// [from_s, to_s] (all of it at from_s when the span is empty).
struct EnergySpan {
  double from_s = 0.0;
  double to_s = 0.0;
  double joules = 0.0;
};

// The store keeps energy per task and per AGV, not per event, so the page
// prorates: each task's energy_j over its start_s..complete_s (its AGV's end
// when not completed), and what each AGV spent beyond its tasks over
// 0..finished_s (end_s when it never parked). The spans add up to the AGVs'
// energy_j, which is the run's total_energy_j.
std::vector<EnergySpan> prorated_energy(const ReplayRun& run);

}  // namespace agvsim
