// A run's records as the store's rows: the runs row (with its KPIs, energy
// ratio and scenario fingerprint), run_params, tasks, agvs, conflicts,
// deadlocks and trace events, one function per table. Every conversion of
// agvsim's values to stored ones (node index -> node id, 0-based AGV ->
// 1-based, counts -> INTEGER) happens here or in shift_rows.cpp, and refuses
// what a column cannot hold by naming table and column. Private to the io library.
#pragma once

#include "agvsim/core/records.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/core/trace.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/store_rows.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace agvsim {

// What every row of one run is made with.
struct RunRowsSource {
  const std::string& store_path;  // for messages
  const Layout& layout;
  std::int64_t run_id = 0;
};

// The runs row; run_id and created_at are left for SQLite to set.
RunRow make_run_row(const std::string& store_path, const RunInfo& info, const RunResult& result, const Layout& layout,
                    const std::vector<Task>& tasks);

// info.params, then every scenario setting not among them.
std::vector<RunParamRow> make_run_param_rows(std::int64_t run_id, const RunInfo& info);

// Refuses a record whose task index is outside `tasks`.
TaskRow make_task_row(const RunRowsSource& source, const TaskRecord& record, const std::vector<Task>& tasks);
AgvRow make_agv_row(const RunRowsSource& source, std::size_t agv, const AgvRecord& record);
ConflictRow make_conflict_row(const RunRowsSource& source, std::size_t index, const ConflictRecord& record);
DeadlockRow make_deadlock_row(const RunRowsSource& source, std::size_t index, const DeadlockRecord& record);
EventRow make_event_row(const RunRowsSource& source, std::size_t seq, const TraceEvent& event);

// "2,5": 0-based AGVs written 1-based, as deadlocks.agvs and gridlocks.agvs hold them.
std::string agv_list(const std::vector<std::size_t>& agvs);

}  // namespace agvsim
