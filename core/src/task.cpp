#include "agvsim/core/task.hpp"

namespace agvsim {

std::string_view to_string(TaskType type) {
  switch (type) {
    case TaskType::delivered: return "delivered";
    case TaskType::transported: return "transported";
    case TaskType::relocated: return "relocated";
  }
  return "?";
}

std::optional<TaskType> parse_task_type(std::string_view text) {
  if (text == "delivered") return TaskType::delivered;
  if (text == "transported") return TaskType::transported;
  if (text == "relocated") return TaskType::relocated;
  return std::nullopt;
}

}  // namespace agvsim
