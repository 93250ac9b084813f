// tasks.csv (id,type,load,unload[,release_s][,payload_kg][,agv][,due_s][,priority])
// and MovingAI .scen files.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/io/csv.hpp"

#include <string>
#include <vector>

namespace agvsim {

// Resolves endpoints against the layout and checks that each can be reached
// from the park nodes; throws InputError with every problem found. `limits`
// bound the file (bytes, rows) before any task is built. A path ending in
// .scen is read as a MovingAI scenario (load_movingai_scen, every entry).
std::vector<Task> load_tasks(const std::string& path, const Layout& layout,
                             const CsvLimits& limits = {});
// The same, also giving each task's line in the file (task_lines[i] for the
// i-th task returned, 1-based) when task_lines is not null.
std::vector<Task> load_tasks(const std::string& path, const Layout& layout, const CsvLimits& limits,
                             std::vector<std::size_t>* task_lines);
// The tasks as a tasks.csv that load_tasks reads back unchanged (names as in
// load_name/unload_name, numbers in their shortest round-trip form, agv
// 1-based): columns id,type,load,unload,release_s,due_s,priority, then
// payload_kg and agv only when some task has them.
std::string format_tasks_csv(const std::vector<Task>& tasks);
// Each scenario line becomes a task from its start cell to its goal cell
// (node ids "r<row>c<col>", as load_movingai_map names them).
std::vector<Task> load_movingai_scen(const std::string& path, const Layout& layout,
                                     std::size_t max_tasks = 0 /* 0 = all */);
// The same, also giving each task's scenario line when task_lines is not null.
std::vector<Task> load_movingai_scen(const std::string& path, const Layout& layout,
                                     std::size_t max_tasks, std::vector<std::size_t>* task_lines);

}  // namespace agvsim
