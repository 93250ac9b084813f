// League of Robot Runners problems (Input_Output_Format.md of the LoRR start
// kit): the JSON problem file, its map, agent file and task file. Locations
// are linearised, row * width + column; the agent and task files start with
// their count and may carry '#' comment lines (the 2026 files do).
#include "agvsim/io/lorr_io.hpp"

#include "id_text.hpp"

#include "agvsim/graph/connectivity.hpp"
#include "agvsim/io/csv.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>

namespace agvsim {
namespace {

// A problem, agent or task file is text of a few MB at most (22,500 tasks: 400 kB).
constexpr std::size_t kMaxLorrFileBytes = std::size_t{64} << 20;

struct NumberedLine {
  std::size_t number = 0;  // 1-based
  std::string_view text;
};

// The lines that carry data: blank and '#' comment lines left out.
std::vector<NumberedLine> data_lines(std::string_view text) {
  std::vector<NumberedLine> lines;
  std::size_t number = 0;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    std::string_view line = text.substr(0, end);
    text.remove_prefix(std::min(end + 1, text.size()));
    ++number;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (line.empty() || line.front() == '#') continue;
    lines.push_back({number, line});
  }
  return lines;
}

// `text` quoted back in a message, or, when it holds a control character
// (invisible there, or driving the terminal), that character's code instead.
std::string quoted(std::string_view text) {
  if (const auto position = first_control_character(text)) {
    return fmt::format("text holding a control character ({})", control_character_code(text, *position));
  }
  return fmt::format("'{}'", text);
}

// Splits "1,2, 3" or "1 2 3" into its fields.
std::vector<std::string_view> location_fields(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t' || text[pos] == ',')) ++pos;
    const std::size_t start = pos;
    while (pos < text.size() && text[pos] != ' ' && text[pos] != '\t' && text[pos] != ',') ++pos;
    if (pos > start) fields.push_back(text.substr(start, pos - start));
  }
  return fields;
}

// Resolves linearised locations on the grid.
class GridCells {
 public:
  explicit GridCells(const Layout& layout) : layout_(layout) {
    const Outline outline = layout.outline();
    width_ = static_cast<long long>(outline.width_m);
    height_ = static_cast<long long>(outline.height_m);
  }
  // The node at `field`, or why there is none.
  std::optional<NodeIndex> node(std::string_view field, std::string& why) const {
    const auto location = parse_integer(field);
    if (!location || *location < 0) {
      why = fmt::format("location {} is not a whole number >= 0", quoted(field));
      return std::nullopt;
    }
    if (*location >= width_ * height_) {
      why = fmt::format("location {} is outside the map of {} rows and {} columns (locations 0 to {})", *location, height_, width_,
                        width_ * height_ - 1);
      return std::nullopt;
    }
    const long long row = *location / width_, col = *location % width_;
    const auto found = layout_.find(fmt::format("r{}c{}", row, col));
    if (!found) why = fmt::format("location {} (row {}, column {}) is blocked on the map", *location, row, col);
    return found;
  }

 private:
  const Layout& layout_;
  long long width_ = 0, height_ = 0;
};

// The count on a file's first data line; throws when it is missing or bad.
std::size_t declared_count(const std::string& path, const std::vector<NumberedLine>& lines, const char* what) {
  if (lines.empty()) throw InputError(path, 0, fmt::format("empty file: expected the number of {} first", what));
  const auto count = parse_integer(lines.front().text);
  if (!count || *count < 0) {
    throw InputError(path, lines.front().number,
                     fmt::format("expected the number of {}, got {}", what, quoted(lines.front().text)));
  }
  const auto count_size = static_cast<std::size_t>(*count);
  if (lines.size() - 1 < count_size) {
    throw InputError(path, lines.back().number,
                     fmt::format("the file declares {} {} but has {}", count_size, what, lines.size() - 1));
  }
  return count_size;
}

std::vector<NodeIndex> read_agents(const std::string& path, const Layout& layout, std::size_t team_size) {
  const std::string text = read_text_file(path, kMaxLorrFileBytes);
  const auto lines = data_lines(text);
  const std::size_t count = declared_count(path, lines, "agents");
  if (count < team_size) {
    throw InputError(path, lines.front().number,
                     fmt::format("{} agents, fewer than the team of {}", count, team_size));
  }
  const GridCells cells(layout);
  DiagnosticSink sink;
  std::vector<NodeIndex> starts;
  std::vector<std::size_t> first_line(layout.node_count(), 0);
  for (std::size_t a = 0; a < team_size; ++a) {
    const NumberedLine& line = lines[a + 1];
    std::string why;
    const auto node = cells.node(line.text, why);
    if (!node) {
      sink.add(path, line.number, fmt::format("agent {}: {}", a, why));
    } else if (first_line[*node] != 0) {
      sink.add(path, line.number,
               fmt::format("agent {} starts at {}, where another agent starts (line {})", a, layout.node(*node).id,
                           first_line[*node]));
    } else {
      first_line[*node] = line.number;
      starts.push_back(*node);
    }
  }
  sink.throw_if_any();
  return starts;
}

void read_tasks(const std::string& path, LorrProblem& problem) {
  const std::string text = read_text_file(path, kMaxLorrFileBytes);
  const auto lines = data_lines(text);
  const std::size_t count = declared_count(path, lines, "tasks");
  const GridCells cells(problem.layout);
  ReachabilityCache reachability(problem.layout);
  DiagnosticSink sink;
  for (std::size_t t = 0; t < count; ++t) {
    const NumberedLine& line = lines[t + 1];
    const auto fields = location_fields(line.text);
    if (fields.empty()) {
      sink.add(path, line.number, fmt::format("task {} has no location", t));
      continue;
    }
    std::vector<NodeIndex> errands;
    for (const std::string_view field : fields) {
      std::string why;
      if (const auto node = cells.node(field, why)) {
        errands.push_back(*node);
      } else {
        sink.add(path, line.number, fmt::format("task {}: {}", t, why));
      }
    }
    if (errands.size() != fields.size()) continue;
    const bool reachable = std::adjacent_find(errands.begin(), errands.end(), [&](NodeIndex a, NodeIndex b) {
                             return !reachability.reaches(a, b);
                           }) == errands.end();
    if (!reachable) {
      sink.add(path, line.number, fmt::format("task {}: its errands cannot be reached one from the other", t));
      continue;
    }
    Task task;
    task.id = fmt::format("{}", t);
    task.type = TaskType::relocated;
    task.load_nodes = {errands.front()};
    task.unload_nodes = {errands.back()};
    task.load_name = problem.layout.node(errands.front()).id;
    task.unload_name = problem.layout.node(errands.back()).id;
    problem.dropped_errands += errands.size() > 2 ? errands.size() - 2 : 0;
    problem.tasks.push_back(std::move(task));
    problem.task_lines.push_back(line.number);
  }
  sink.throw_if_any();
}

// The problem file's members, each refused at its JSON pointer.
struct ProblemMembers {
  std::string map_file, agent_file, task_file;
  std::size_t team_size = 0;
  double tasks_reveal = 1.0;
  std::size_t agent_counter = 1;
};

ProblemMembers read_problem_members(const std::string& path) {
  const std::string text = read_text_file(path, kMaxLorrFileBytes);
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    const auto before = text.substr(0, std::min<std::size_t>(error.byte, text.size()));
    const auto line = static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n')) + 1;
    throw InputError(path, line, fmt::format("not valid JSON: {}", error.what()));
  }
  if (!json.is_object()) throw InputError(path, 0, "the problem is not a JSON object");
  DiagnosticSink sink;
  ProblemMembers m;
  auto file_member = [&](const char* key, std::string& out) {
    const auto it = json.find(key);
    if (it == json.end()) {
      sink.add(path, 0, fmt::format("/{}: missing (a path relative to the problem file)", key));
    } else if (!it->is_string() || it->get<std::string>().empty()) {
      sink.add(path, 0, fmt::format("/{}: expected a file path, got {}", key, it->dump()));
    } else if (const auto position = first_control_character(it->get_ref<const std::string&>())) {
      // The name is shown in every diagnostic about that file.
      sink.add(path, 0, fmt::format("/{}: the file name holds a control character ({})", key,
                                    control_character_code(it->get_ref<const std::string&>(), *position)));
    } else {
      out = (std::filesystem::path(path).parent_path() / it->get<std::string>()).string();
    }
  };
  file_member("mapFile", m.map_file);
  file_member("agentFile", m.agent_file);
  file_member("taskFile", m.task_file);
  auto whole_member = [&](const char* key, bool required, std::size_t& out) {
    const auto it = json.find(key);
    if (it == json.end()) {
      if (required) sink.add(path, 0, fmt::format("/{}: missing (a whole number >= 1)", key));
    } else if (!it->is_number_integer() || it->get<long long>() < 1) {
      sink.add(path, 0, fmt::format("/{}: expected a whole number >= 1, got {}", key, it->dump()));
    } else {
      out = it->get<std::size_t>();
    }
  };
  whole_member("teamSize", true, m.team_size);
  whole_member("agentCounter", false, m.agent_counter);
  if (const auto it = json.find("numTasksReveal"); it == json.end()) {
    sink.add(path, 0, "/numTasksReveal: missing (teamSize x this many tasks are revealed)");
  } else if (!it->is_number() || !(it->get<double>() >= 1.0)) {
    // Below 1 some robot could have no task to see; agvsim's release (every
    // task open, first come first served) cannot hold tasks back like that.
    sink.add(path, 0, fmt::format("/numTasksReveal: expected a number >= 1, got {}", it->dump()));
  } else {
    m.tasks_reveal = it->get<double>();
  }
  sink.throw_if_any();
  return m;
}

}  // namespace

bool is_lorr_problem_path(std::string_view path) {
  return path.ends_with(".json") && !path.ends_with(".lif.json");
}

LorrProblem load_lorr_problem(const std::string& path, std::size_t team_size, const LayoutLimits& limits) {
  const ProblemMembers members = read_problem_members(path);
  if (team_size > members.team_size) {
    throw InputError(path, 0, fmt::format("/teamSize: the problem has a team of {}, fewer than the {} AGVs asked for",
                                          members.team_size, team_size));
  }
  LorrProblem problem;
  problem.map_file = members.map_file;
  problem.team_size = team_size > 0 ? team_size : members.team_size;
  problem.tasks_reveal = members.tasks_reveal;
  problem.agent_counter = members.agent_counter;
  problem.layout = load_lorr_map(members.map_file, limits);
  problem.starts = read_agents(members.agent_file, problem.layout, problem.team_size);
  read_tasks(members.task_file, problem);
  return problem;
}

}  // namespace agvsim
