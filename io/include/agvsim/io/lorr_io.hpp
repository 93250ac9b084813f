// League of Robot Runners (LoRR, the start kit of the MAPF competition)
// problems: a JSON problem file naming a grid map, an agent file (start
// cells) and a task file (cells to visit in order), read into a layout, a
// fleet's start nodes and a shift's orders. docs/formats.md, "League of
// Robot Runners problems", says how LoRR's task reveal maps onto agvsim.
#pragma once

#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/io/layout_io.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

struct LorrProblem {
  std::string map_file;    // the problem's mapFile, resolved against the problem's folder
  Layout layout;           // the map as a 4-connected grid, cells "r<row>c<col>" 1 m apart
  std::size_t team_size = 0;        // AGVs: teamSize, or fewer when asked for
  double tasks_reveal = 1.0;        // numTasksReveal: teamSize x this many tasks are in the pool
  std::size_t agent_counter = 1;    // LoRR ticks per action; agvsim's grid motion makes each action 1 s
  std::vector<NodeIndex> starts;    // AGV i starts at starts[i] (the agent file's first team_size cells)
  std::vector<Task> tasks;          // in file order, id = the LoRR task id (0-based line)
  std::vector<std::size_t> task_lines;  // task i's line in the task file
  // Errands between a task's first and last cell, which agvsim's two-stop
  // task (load, unload) cannot hold: dropped, and counted here.
  std::size_t dropped_errands = 0;
};

// Whether `path` is read as a LoRR problem: a .json that is not a VDA LIF file (.lif.json).
bool is_lorr_problem_path(std::string_view path);

// Reads the problem and its three files; team_size > 0 takes only the first
// team_size agents (at most the problem's teamSize). Throws InputError with
// every problem found: file:line for the map, agent and task files, the JSON
// pointer for the problem file (`problem.json: /teamSize: ...`).
LorrProblem load_lorr_problem(const std::string& path, std::size_t team_size = 0, const LayoutLimits& limits = {});

// A LoRR map: the MovingAI octile format, with 'E' (emitter) and 'S'
// (service point) cells passable.
Layout load_lorr_map(const std::string& map_file, const LayoutLimits& limits = {});

}  // namespace agvsim
