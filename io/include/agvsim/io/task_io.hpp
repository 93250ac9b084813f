// tasks.csv (id,type,load,unload[,release_s][,payload_kg][,agv]) and MovingAI .scen files.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"

#include <string>
#include <vector>

namespace agvsim {

// Resolves endpoints against the layout and checks that each can be reached
// from the park nodes; throws InputError with every problem found.
std::vector<Task> load_tasks(const std::string& path, const Layout& layout);
// Each scenario line becomes a task from its start cell to its goal cell
// (node ids "r<row>c<col>", as load_movingai_map names them).
std::vector<Task> load_movingai_scen(const std::string& path, const Layout& layout,
                                     std::size_t max_tasks = 0 /* 0 = all */);

}  // namespace agvsim
