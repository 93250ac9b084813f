// `agvsim layout validate PATH [--tasks FILE]`,
// `agvsim layout render PATH -o map.svg [--tasks FILE]` and
// `agvsim layout generate --agvs N -o DIR` (a grid warehouse sized for N AGVs).
#include "atomic_write.hpp"
#include "command.hpp"

#include "agvsim/graph/connectivity.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/reports/layout_map.hpp"

#include <fmt/format.h>

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace agvsim::cli {
namespace {

struct LayoutArguments {
  std::string path;        // layout folder or MovingAI .map
  std::string tasks_path;  // optional tasks.csv
};

struct RenderArguments {
  LayoutArguments layout;
  std::string output_path;
  LayoutMapOptions map;
};

// `layout generate` refuses larger fleets: their layouts (about 15 nodes per
// AGV) would stay within LayoutLimits::max_nodes, but take minutes to simulate.
constexpr std::size_t kMaxGeneratedFleet = 20'000;

// How many unreachable node ids a failed check names before "...".
constexpr std::size_t kListedUnreachable = 10;

void add_layout_arguments(CLI::App& command, LayoutArguments& arguments) {
  command.add_option("PATH", arguments.path, "Layout folder (nodes.csv, edges.csv, ...) or MovingAI .map")
      ->required();
  command.add_option("--tasks", arguments.tasks_path,
                     "tasks.csv to check against the layout (endpoints exist and are reachable)");
}

std::string join_counts(const std::map<std::string, std::size_t>& counts) {
  std::string out;
  for (const auto& [name, count] : counts) {
    if (!out.empty()) out += ", ";
    out += fmt::format("{} {}", name, count);
  }
  return out;
}

void print_summary(const std::string& path, const Layout& layout) {
  const auto outline = layout.outline();
  fmt::print("layout: {}\n", path);
  fmt::print("outline: {:g} x {:g} m{}\n", outline.width_m, outline.height_m,
             layout.has_explicit_outline() ? "" : " (bounding box)");

  std::string by_kind;
  for (int k = 0; k < kNodeKindCount; ++k) {
    const auto kind = static_cast<NodeKind>(k);
    if (!by_kind.empty()) by_kind += ", ";
    by_kind += fmt::format("{} {}", to_string(kind), layout.nodes_of_kind(kind).size());
  }
  fmt::print("nodes: {} ({})\n", layout.node_count(), by_kind);

  std::size_t narrow = 0, wide = 0, one_way = 0;
  for (const auto& aisle : layout.aisles()) {
    (aisle.lanes > 1 ? wide : narrow) += 1;
    if (aisle.direction == AisleDirection::forward) ++one_way;
  }
  fmt::print("aisles: {} (narrow {}, wide {}; one-way {}, two-way {})\n", layout.aisle_count(),
             narrow, wide, one_way, layout.aisle_count() - one_way);

  std::map<std::string, std::size_t> obstacle_kinds;
  for (const auto& o : layout.obstacles()) ++obstacle_kinds[o.kind];
  const auto racks = obstacle_kinds.contains("rack") ? obstacle_kinds.at("rack") : 0;
  fmt::print("racks: {}\n", racks);
  fmt::print("obstacles: {}{}\n", layout.obstacles().size(),
             obstacle_kinds.empty() ? "" : fmt::format(" ({})", join_counts(obstacle_kinds)));
}

// Prints the connectivity line; false when some node cannot be reached from the parks.
bool check_connectivity(const Layout& layout) {
  const auto strong = strong_component_count(layout);
  const auto weak = weak_component_count(layout);
  const auto parks = layout.nodes_of_kind(NodeKind::park);
  std::string line = fmt::format("connectivity: {} strongly connected component{}, {} weakly", strong,
                                 strong == 1 ? "" : "s", weak);
  if (parks.empty()) {
    fmt::print("{}; no park nodes, reachability from parks not checked\n", line);
    return true;
  }
  const auto reached = reachable_from(layout, parks);
  std::vector<std::string> unreachable;
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    if (!reached[n]) unreachable.push_back(layout.node(n).id);
  }
  if (unreachable.empty()) {
    fmt::print("{}; all {} nodes reachable from the {} parks\n", line, layout.node_count(),
               parks.size());
    return true;
  }
  fmt::print("{}; {} nodes NOT reachable from the parks\n", line, unreachable.size());
  std::string names;
  for (std::size_t i = 0; i < unreachable.size() && i < kListedUnreachable; ++i) {
    names += (i == 0 ? "" : ", ") + unreachable[i];
  }
  if (unreachable.size() > kListedUnreachable) names += ", ...";
  fmt::print(stderr, "agvsim: {} nodes cannot be reached from any park: {}\n", unreachable.size(),
             names);
  return false;
}

void print_tasks(const std::vector<Task>& tasks) {
  std::map<std::string, std::size_t> by_type;
  for (const auto& t : tasks) ++by_type[std::string(to_string(t.type))];
  fmt::print("tasks: {} checked ({}), every endpoint exists and is reachable from the parks\n",
             tasks.size(), join_counts(by_type));
}

int validate(const LayoutArguments& arguments) {
  const auto layout = load_layout(arguments.path);
  print_summary(arguments.path, layout);
  const bool connected = check_connectivity(layout);
  if (!arguments.tasks_path.empty()) print_tasks(load_tasks(arguments.tasks_path, layout));
  fmt::print("{}\n", connected ? "valid" : "INVALID");
  return connected ? kExitOk : kExitInvalidInput;
}

int render(const RenderArguments& arguments) {
  const auto layout = load_layout(arguments.layout.path);
  std::vector<Task> tasks;
  if (!arguments.layout.tasks_path.empty()) tasks = load_tasks(arguments.layout.tasks_path, layout);
  auto map = arguments.map;
  if (map.title.empty()) map.title = fmt::format("agvsim layout: {}", arguments.layout.path);
  write_file_atomically(arguments.output_path, render_layout_svg(layout, tasks, map));
  fmt::print("wrote {} ({} nodes, {} aisles{})\n", arguments.output_path, layout.node_count(),
             layout.aisle_count(), tasks.empty() ? "" : fmt::format(", {} tasks", tasks.size()));
  return kExitOk;
}

struct GenerateArguments {
  std::size_t agvs = 0;
  std::string output_folder;
};

int generate(const GenerateArguments& arguments) {
  const auto config = grid_warehouse_for_fleet(arguments.agvs);
  const auto layout = make_grid_warehouse(config);
  std::filesystem::create_directories(arguments.output_folder);
  write_layout_folder(layout, arguments.output_folder);
  fmt::print("grid warehouse for {} AGVs: {} x {} rack blocks, {} parks, {} doors, {} chargers, "
             "{} repair bays\n",
             arguments.agvs, config.block_rows, config.block_columns, config.park_count,
             config.door_count, config.charger_count, config.repair_count);
  print_summary(arguments.output_folder, layout);
  return check_connectivity(layout) ? kExitOk : kExitInvalidInput;
}

}  // namespace

void add_layout_commands(CLI::App& app, CommandActions& actions) {
  auto* layout = app.add_subcommand("layout", "Check, draw or generate a warehouse layout");
  layout->require_subcommand(1);

  // Arguments live on the heap, shared with the actions, because the parser
  // writes into them after this function has returned.
  auto checked = std::make_shared<LayoutArguments>();
  auto* validate_command = layout->add_subcommand(
      "validate", "Read a layout (and tasks), print a summary; exit 0 only when it is valid");
  add_layout_arguments(*validate_command, *checked);
  actions.push_back({validate_command, [checked] { return validate(*checked); }});

  auto drawn = std::make_shared<RenderArguments>();
  auto* render_command = layout->add_subcommand("render", "Draw a layout (and tasks) as an SVG map");
  add_layout_arguments(*render_command, drawn->layout);
  render_command->add_option("-o,--output", drawn->output_path, "SVG file to write")->required();
  render_command->add_option("--scale", drawn->map.px_per_m, "Pixels per metre")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  render_command->add_option("--title", drawn->map.title, "Title shown on the map");
  render_command->add_flag("--label-waypoints", drawn->map.label_waypoints,
                           "Also print the ids of waypoint (junction) nodes");
  actions.push_back({render_command, [drawn] { return render(*drawn); }});

  auto generated = std::make_shared<GenerateArguments>();
  auto* generate_command = layout->add_subcommand(
      "generate", "Write a grid warehouse sized for a fleet (scaling studies) as a layout folder");
  generate_command->add_option("--agvs", generated->agvs, "Fleet size the warehouse is made for")
      ->required()
      ->check(CLI::Range(std::size_t{1}, kMaxGeneratedFleet));
  generate_command->add_option("-o,--output", generated->output_folder, "Layout folder to write")
      ->required();
  actions.push_back({generate_command, [generated] { return generate(*generated); }});
}

}  // namespace agvsim::cli
