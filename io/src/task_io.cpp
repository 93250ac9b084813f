// Reading tasks.csv (docs/formats.md): each task's endpoints are resolved
// against the layout, must be reachable from the park nodes, and its unload
// must be reachable from its load. Writing it back, for generated orders.
#include "agvsim/io/task_io.hpp"

#include "agvsim/graph/connectivity.hpp"
#include "agvsim/io/csv.hpp"
#include "agvsim/io/csv_table.hpp"
#include "agvsim/io/input_error.hpp"

#include "id_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iterator>
#include <limits>
#include <unordered_map>

namespace agvsim {
namespace {

CsvSchema task_schema() {
  return {{"id", "type", "load", "unload"}, {"release_s", "payload_kg", "agv", "due_s", "priority"}};
}

std::vector<NodeIndex> resolve_endpoint(const Layout& layout, CsvRecord& record,
                                        const char* column) {
  const auto name = read_id(record, column, Presence::required);
  if (!name) return {};
  auto nodes = layout.resolve(*name);
  if (nodes.empty()) record.report(fmt::format("{} '{}' is not a node id or alias", column, *name));
  return nodes;
}

// "'D2'" for a node id, "'Door' (node 'D2')" when an alias named it.
std::string endpoint_text(const Layout& layout, std::string_view name, NodeIndex node) {
  const std::string& id = layout.node(node).id;
  if (id == name) return fmt::format("'{}'", id);
  return fmt::format("'{}' (node '{}')", name, id);
}

void check_reachability(const Layout& layout, const std::vector<bool>& from_parks,
                        ReachabilityCache& reachability, const Task& task, CsvRecord& record) {
  if (!from_parks.empty()) {
    for (const auto* side : {&task.load_nodes, &task.unload_nodes}) {
      const bool is_load = side == &task.load_nodes;
      for (NodeIndex n : *side) {
        if (from_parks[n]) continue;
        record.report(fmt::format("{} {} cannot be reached from any park node",
                                  is_load ? "load" : "unload",
                                  endpoint_text(layout, is_load ? task.load_name : task.unload_name, n)));
      }
    }
  }
  for (NodeIndex load : task.load_nodes) {
    bool reached = false;
    for (NodeIndex unload : task.unload_nodes) reached = reached || reachability.reaches(load, unload);
    if (!reached) {
      record.report(fmt::format("unload '{}' cannot be reached from load {}", task.unload_name,
                                endpoint_text(layout, task.load_name, load)));
    }
  }
}

}  // namespace

std::vector<Task> load_tasks(const std::string& path, const Layout& layout,
                             const CsvLimits& limits) {
  return load_tasks(path, layout, limits, nullptr);
}

std::vector<Task> load_tasks(const std::string& path, const Layout& layout, const CsvLimits& limits,
                             std::vector<std::size_t>* task_lines) {
  // Every command reads its --tasks through here (render, examples, scenario
  // folders too), so a MovingAI scenario is never parsed as CSV.
  if (path.ends_with(".scen")) return load_movingai_scen(path, layout, 0, task_lines);
  if (task_lines != nullptr) task_lines->clear();
  DiagnosticSink sink;
  auto table = read_csv_table(path, task_schema(), sink, limits);
  if (!table || !table->header_ok()) {
    sink.throw_if_any();
    return {};
  }
  const auto parks = layout.nodes_of_kind(NodeKind::park);
  // Without park nodes (a MovingAI grid) there is no depot to check against.
  const std::vector<bool> from_parks = parks.empty() ? std::vector<bool>{}
                                                     : reachable_from(layout, parks);
  ReachabilityCache reachability(layout);
  std::unordered_map<std::string, std::size_t> first_line;
  std::vector<Task> tasks;
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    Task task;
    if (const auto id = read_id(record, "id", Presence::required)) {
      task.id = std::string(*id);
      const auto [it, inserted] = first_line.emplace(task.id, record.line());
      if (!inserted) {
        record.report(fmt::format("duplicate task id '{}' (first on line {})", *id, it->second));
      }
    }
    if (const auto type = record.word("type", Presence::required)) {
      if (const auto parsed = parse_task_type(*type)) {
        task.type = *parsed;
      } else {
        record.report(fmt::format(
            "unknown task type '{}' (expected delivered, transported or relocated)", *type));
      }
    }
    task.load_name = std::string(record.text("load"));
    task.unload_name = std::string(record.text("unload"));
    task.load_nodes = resolve_endpoint(layout, record, "load");
    task.unload_nodes = resolve_endpoint(layout, record, "unload");
    if (const auto release = record.real("release_s", Presence::optional)) {
      if (*release < 0.0) record.report(fmt::format("release_s must not be negative, got {}", *release));
      task.release_s = *release;
    }
    if (const auto payload = record.real("payload_kg", Presence::optional)) {
      if (*payload < 0.0) {
        record.report(fmt::format("payload_kg must not be negative, got {}", *payload));
      }
      task.payload_kg = *payload;
    }
    if (const auto agv = record.integer("agv", Presence::optional)) {
      if (*agv < 1) {
        record.report(fmt::format("agv must be at least 1 (AGVs are numbered from 1), got {}", *agv));
      } else {
        task.agv = static_cast<std::size_t>(*agv - 1);
      }
    }
    if (const auto due = record.real("due_s", Presence::optional)) {
      if (*due < task.release_s) {
        record.report(fmt::format("due_s {} is before release_s {}", *due, task.release_s));
      }
      task.due_s = *due;
    }
    if (const auto priority = record.integer("priority", Presence::optional)) {
      if (*priority < std::numeric_limits<int>::min() || *priority > std::numeric_limits<int>::max()) {
        record.report(fmt::format("priority {} is out of range ({} to {})", *priority,
                                  std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
      } else {
        task.priority = static_cast<int>(*priority);
      }
    }
    if (!task.load_nodes.empty() && !task.unload_nodes.empty()) {
      check_reachability(layout, from_parks, reachability, task, record);
    }
    if (!record.ok()) continue;
    tasks.push_back(std::move(task));
    if (task_lines != nullptr) task_lines->push_back(record.line());
  }
  sink.throw_if_any();
  return tasks;
}

std::string format_tasks_csv(const std::vector<Task>& tasks) {
  const bool any_payload =
      std::any_of(tasks.begin(), tasks.end(), [](const Task& t) { return t.payload_kg.has_value(); });
  const bool any_agv =
      std::any_of(tasks.begin(), tasks.end(), [](const Task& t) { return t.agv.has_value(); });
  std::string text = "id,type,load,unload,release_s,due_s,priority";
  if (any_payload) text += ",payload_kg";
  if (any_agv) text += ",agv";
  text += '\n';
  auto out = std::back_inserter(text);
  for (const Task& t : tasks) {
    fmt::format_to(out, "{},{},{},{},{},{},{}", csv_quoted(t.id), to_string(t.type),
                   csv_quoted(t.load_name), csv_quoted(t.unload_name), t.release_s,
                   t.due_s ? fmt::format("{}", *t.due_s) : "", t.priority);
    if (any_payload) fmt::format_to(out, ",{}", t.payload_kg ? fmt::format("{}", *t.payload_kg) : "");
    if (any_agv) fmt::format_to(out, ",{}", t.agv ? fmt::format("{}", *t.agv + 1) : "");
    text += '\n';
  }
  return text;
}

}  // namespace agvsim
