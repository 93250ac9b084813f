#include "agvsim/reports/replay_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace agvsim {
namespace {

using Rows = std::vector<std::vector<std::string>>;

// query() returns text; REAL in the shortest form that reads back exactly.
double as_double(const std::string& text) { return text.empty() ? 0.0 : std::stod(text); }
std::size_t as_count(const std::string& text) { return text.empty() ? 0 : std::stoul(text); }
std::optional<double> as_optional_double(const std::string& text) {
  if (text.empty()) return std::nullopt;
  return std::stod(text);
}

}  // namespace

ReplayRun read_replay_run(const ResultStore& store, std::int64_t run_id) {
  const std::vector<std::string> id{std::to_string(run_id)};
  const Rows runs = store.query(
      "SELECT policy, layout, status, end_s, makespan_s, total_energy_j FROM runs WHERE run_id = ?1", id);
  if (runs.empty()) {
    const Rows known = store.query("SELECT count(*), min(run_id), max(run_id) FROM runs");
    const std::string range = known.empty() || known[0][0] == "0"
                                  ? std::string("it has no runs")
                                  : fmt::format("its runs are {}..{}", known[0][1], known[0][2]);
    throw std::runtime_error(fmt::format("{}: no run {} ({})", store.path(), run_id, range));
  }
  ReplayRun run;
  run.run_id = run_id;
  run.policy = runs[0][0];
  run.layout = runs[0][1];
  run.status = runs[0][2];
  run.end_s = as_double(runs[0][3]);
  run.makespan_s = as_double(runs[0][4]);
  run.total_energy_j = as_double(runs[0][5]);

  for (const auto& row : store.query(
           "SELECT time_s, kind, agv, node, to_node, value FROM events WHERE run_id = ?1 ORDER BY seq", id)) {
    run.events.push_back({as_double(row[0]), row[1], as_count(row[2]), row[3], row[4], as_double(row[5])});
  }
  if (run.events.empty()) {
    throw std::runtime_error(fmt::format(
        "{}: run {} was stored without its trace, so there is nothing to replay; re-run it with "
        "`agvsim simulate --trace --db {}` (and the same options) and replay the new run",
        store.path(), run_id, store.path()));
  }
  for (const auto& row : store.query(
           "SELECT agv, home_node, energy_j, finished_s FROM agvs WHERE run_id = ?1 ORDER BY agv", id)) {
    run.agvs.push_back({as_count(row[0]), row[1], as_double(row[2]), as_optional_double(row[3])});
  }
  for (const auto& row : store.query(
           "SELECT task_id, agv, start_s, complete_s, energy_j FROM tasks WHERE run_id = ?1 ORDER BY task_index",
           id)) {
    ReplayTask task{row[0], std::nullopt, as_optional_double(row[2]), as_optional_double(row[3]),
                    as_double(row[4])};
    if (!row[1].empty()) task.agv = as_count(row[1]);
    run.tasks.push_back(std::move(task));
  }
  for (const auto& row : store.query(
           "SELECT time_s, kind, agv, blocker, node, duration_s FROM conflicts WHERE run_id = ?1 "
           "ORDER BY conflict_index",
           id)) {
    run.conflicts.push_back(
        {as_double(row[0]), row[1], as_count(row[2]), as_count(row[3]), row[4], as_double(row[5])});
  }
  for (const auto& row : store.query("SELECT time_s, since_s, freed_s, orders_affected FROM gridlocks "
                                     "WHERE run_id = ?1 ORDER BY gridlock_index",
                                     id)) {
    run.gridlocks.push_back({as_double(row[0]), as_double(row[1]), as_optional_double(row[2]), as_count(row[3]),
                             {}, {}});
  }
  for (const auto& row : store.query("SELECT gridlock_index, agv, node FROM gridlock_agvs WHERE run_id = ?1 "
                                     "ORDER BY gridlock_index, agv",
                                     id)) {
    const std::size_t episode = as_count(row[0]);
    if (episode >= run.gridlocks.size()) continue;  // the foreign key keeps this from happening
    run.gridlocks[episode].agvs.push_back(as_count(row[1]));
    run.gridlocks[episode].nodes.push_back(row[2]);
  }
  return run;
}

std::vector<EnergySpan> prorated_energy(const ReplayRun& run) {
  std::vector<EnergySpan> spans;
  for (const ReplayAgv& agv : run.agvs) {
    const double window_end_s = agv.finished_s.value_or(run.end_s);
    double in_tasks_j = 0.0;
    for (const ReplayTask& task : run.tasks) {
      if (task.agv != agv.agv || task.energy_j == 0.0) continue;
      const double from_s = task.start_s.value_or(0.0);
      spans.push_back({from_s, std::max(from_s, task.complete_s.value_or(window_end_s)), task.energy_j});
      in_tasks_j += task.energy_j;
    }
    const double rest_j = agv.energy_j - in_tasks_j;
    if (rest_j != 0.0) spans.push_back({0.0, window_end_s, rest_j});
  }
  return spans;
}

}  // namespace agvsim
