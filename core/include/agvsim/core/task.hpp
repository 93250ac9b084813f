// A transfer task (an order, in a shift): pick goods up at one node, drop
// them at another.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

// The paper's three kinds of goods (Section 5.1).
enum class TaskType : std::uint8_t { delivered, transported, relocated };
std::string_view to_string(TaskType type);
std::optional<TaskType> parse_task_type(std::string_view text);

struct Task {
  std::string id;
  TaskType type = TaskType::delivered;
  std::string load_name;    // as written in the file: a node id or an alias
  std::string unload_name;
  std::vector<NodeIndex> load_nodes;    // candidates; an alias names several
  std::vector<NodeIndex> unload_nodes;
  double release_s = 0.0;
  std::optional<double> payload_kg;     // unset: the energy model's default payload
  std::optional<std::size_t> agv;       // 0-based fleet index; the file writes 1-based
  std::optional<double> due_s;          // when the order should be done (reported, not enforced)
  int priority = 0;                     // higher first among waiting orders (dynamic dispatch)
};

}  // namespace agvsim
