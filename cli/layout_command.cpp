// `agvsim layout validate PATH [--tasks FILE] [--agvs N] [--strict]`,
// `agvsim layout render PATH -o map.svg [--tasks FILE]` and
// `agvsim layout generate --agvs N -o DIR [--style drive-through|compact]` (a grid
// warehouse sized for N AGVs),
// `agvsim layout import FILE.lif.json|MODEL.xml -o DIR` and `agvsim layout export DIR
// --format lif|opentcs -o FILE` (VDA LIF and openTCS plant models, layout_exchange.cpp).
#include "atomic_write.hpp"
#include "command.hpp"
#include "layout_exchange.hpp"
#include "layout_findings.hpp"
#include "number_checks.hpp"

#include "agvsim/core/simulation.hpp"
#include "agvsim/graph/connectivity.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/reports/layout_map.hpp"

#include <fmt/format.h>

#include <algorithm>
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

struct ValidateArguments {
  LayoutArguments layout;
  std::size_t agvs = 0;  // 0: as simulate --tasks, one AGV per task
  bool strict = false;   // warnings make the layout INVALID
};

struct RenderArguments {
  LayoutArguments layout;
  std::string output_path;
  LayoutMapOptions map;
};

// `layout generate` refuses larger fleets: their layouts (about 15 nodes per
// AGV) would stay within LayoutLimits::max_nodes, but take minutes to simulate.
constexpr std::size_t kMaxGeneratedFleet = 20'000;

// How many unreachable nodes a failed check names before "...".
constexpr std::size_t kListedUnreachable = 10;
// Warnings listed per trap kind; the rest are counted (a MovingAI grid can
// have thousands of long one-lane corridors).
constexpr std::size_t kListedWarningsPerKind = 20;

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

// Where the fleet starts, as simulate starts it: at the park spots, at each
// AGV's first load node (a layout without parks), or at the .scen start cells
// (a MovingAI run, parks or not: run_pipeline's start_at_scen_cells).
enum class FleetStart { parks, first_load, scen_cells };

FleetStart fleet_start_of(const Layout& layout, const std::string& tasks_path) {
  if (tasks_path.ends_with(".scen")) return FleetStart::scen_cells;
  return layout.nodes_of_kind(NodeKind::park).empty() ? FleetStart::first_load : FleetStart::parks;
}

// Prints the connectivity line; false when some node cannot be reached from the
// parks, each of the first such nodes then named on stderr (with its line when
// `source` is given). A MovingAI run does not start at the parks: each AGV's
// tasks are checked from its start cell instead (check_task_plan).
bool check_connectivity(const Layout& layout, FleetStart start, const LayoutSourceLines* source = nullptr) {
  const auto strong = strong_component_count(layout);
  const auto weak = weak_component_count(layout);
  const auto parks = layout.nodes_of_kind(NodeKind::park);
  std::string line = fmt::format("connectivity: {} strongly connected component{}, {} weakly", strong,
                                 strong == 1 ? "" : "s", weak);
  if (start == FleetStart::scen_cells) {
    fmt::print("{}; the AGVs start at their .scen start cells, not at parks: reachability from parks not checked\n",
               line);
    return true;
  }
  if (parks.empty()) {
    fmt::print("{}; no park nodes, reachability from parks not checked\n", line);
    return true;
  }
  const auto reached = reachable_from(layout, parks);
  std::vector<NodeIndex> unreachable;
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    if (!reached[n]) unreachable.push_back(n);
  }
  if (unreachable.empty()) {
    fmt::print("{}; all {} nodes reachable from the {} parks\n", line, layout.node_count(),
               parks.size());
    return true;
  }
  fmt::print("{}; {} nodes NOT reachable from the parks\n", line, unreachable.size());
  std::string names;
  for (std::size_t i = 0; i < unreachable.size() && i < kListedUnreachable; ++i) {
    const std::string& id = layout.node(unreachable[i]).id;
    names += (i == 0 ? "" : ", ") + id;
    if (source == nullptr) continue;
    fmt::print(stderr, "{}\n", format_diagnostic({source->nodes_file, source->node_line.at(unreachable[i]),
                                                 fmt::format("node '{}' cannot be reached from any park", id)}));
  }
  if (unreachable.size() > kListedUnreachable) names += ", ...";
  fmt::print(stderr, "agvsim: {} nodes cannot be reached from any park: {}\n", unreachable.size(),
             names);
  return false;
}

void print_tasks(const std::vector<Task>& tasks, FleetStart start) {
  std::map<std::string, std::size_t> by_type;
  for (const auto& t : tasks) ++by_type[std::string(to_string(t.type))];
  const char* from = start == FleetStart::parks        ? "from the parks"
                     : start == FleetStart::scen_cells ? "from its AGV's .scen start cell"
                                                       : "(unload from load)";
  fmt::print("tasks: {} checked ({}), every endpoint exists and is reachable {}\n", tasks.size(),
             join_counts(by_type), from);
}

// The tasks as `simulate --tasks FILE [--agvs N]` reads them: a .scen keeps
// its first N lines.
TaskSource read_tasks(const std::string& path, const Layout& layout, std::size_t agvs) {
  TaskSource source{path, {}, {}};
  source.tasks = path.ends_with(".scen") ? load_movingai_scen(path, layout, agvs, &source.lines)
                                         : load_tasks(path, layout, {}, &source.lines);
  return source;
}

void print_fleet(const TaskPlanCheck& check, std::size_t agvs, const std::vector<Finding>& errors,
                 FleetStart start) {
  const std::string fleet = fmt::format("fleet: {} AGVs ({})", check.fleet,
                                        agvs ? "--agvs" : "one per task, as simulate --tasks");
  if (errors.empty()) {
    const char* home = start == FleetStart::parks        ? "its park spot"
                       : start == FleetStart::scen_cells ? "its .scen start cell"
                                                         : "its first load node";
    fmt::print("{}; every AGV's tasks chain from {} and back\n", fleet, home);
  } else {
    fmt::print("{}; {} problem{} simulate would refuse\n", fleet, errors.size(), errors.size() == 1 ? "" : "s");
  }
}

int validate(const ValidateArguments& arguments) {
  const auto& path = arguments.layout.path;
  LayoutSourceLines source;
  const auto layout = load_layout(path, {}, &source);
  print_summary(path, layout);
  const FleetStart start = fleet_start_of(layout, arguments.layout.tasks_path);
  const bool connected = check_connectivity(layout, start, &source);
  std::vector<Finding> errors;
  if (!arguments.layout.tasks_path.empty()) {
    const auto tasks = read_tasks(arguments.layout.tasks_path, layout, arguments.agvs);
    print_tasks(tasks.tasks, start);
    // A .scen entry's start cell is its task's load node; AGV i runs entry i.
    std::vector<NodeIndex> start_cells;
    if (start == FleetStart::scen_cells) {
      const std::size_t fleet = arguments.agvs ? arguments.agvs : fleet_size_for(tasks.tasks);
      for (std::size_t i = 0; i < fleet && i < tasks.tasks.size(); ++i) {
        start_cells.push_back(tasks.tasks[i].load_nodes.front());
      }
    }
    const auto check = check_task_plan(layout, tasks.tasks, arguments.agvs, start_cells);
    errors = task_plan_errors(check, tasks, source);
    print_fleet(check, arguments.agvs, errors, start);
  } else if (arguments.agvs > 0 && start == FleetStart::parks) {
    // Without tasks only the park spots can be held against the fleet.
    const auto check = check_task_plan(layout, {}, arguments.agvs);
    errors = task_plan_errors(check, TaskSource{}, source);
  }
  const auto warnings = trap_warnings(layout, source);
  print_warnings(warnings, kListedWarningsPerKind);
  print_errors(errors);
  if (warnings.empty()) {
    fmt::print("traps: none found\n");
  } else {
    fmt::print("traps: {} warning{} ({})\n", warnings.size(), warnings.size() == 1 ? "" : "s",
               count_by_kind(warnings));
  }
  const bool strict_failure = arguments.strict && !warnings.empty();
  if (strict_failure) fmt::print(stderr, "agvsim: --strict: {} trap warnings count as errors\n", warnings.size());
  if (!connected || !errors.empty() || strict_failure) {
    fmt::print("INVALID\n");
    return kExitInvalidInput;
  }
  if (warnings.empty()) {
    fmt::print("valid\n");
  } else {
    fmt::print("valid with {} warning{}\n", warnings.size(), warnings.size() == 1 ? "" : "s");
  }
  return kExitOk;
}

int render(const RenderArguments& arguments) {
  const auto layout = load_layout(arguments.layout.path);
  std::vector<Task> tasks;
  if (!arguments.layout.tasks_path.empty()) tasks = load_tasks(arguments.layout.tasks_path, layout);
  auto map = arguments.map;
  if (map.title.empty()) map.title = fmt::format("agvsim layout: {}", arguments.layout.path);
  write_file_atomically(arguments.output_path, render_layout_svg(layout, tasks, map));
  fmt::print(status_stream_for(arguments.output_path), "wrote {} ({} nodes, {} aisles{})\n", arguments.output_path,
             layout.node_count(), layout.aisle_count(), tasks.empty() ? "" : fmt::format(", {} tasks", tasks.size()));
  return kExitOk;
}

struct GenerateArguments {
  std::size_t agvs = 0;
  std::string output_folder;
  std::string style = "drive-through";  // or "compact" (checked by the option)
};

int generate(const GenerateArguments& arguments) {
  const GridStyle style = arguments.style == "compact" ? GridStyle::compact : GridStyle::drive_through;
  const FleetSizing sizing = style == GridStyle::compact ? compact_fleet_sizing() : FleetSizing{};
  const auto config = grid_warehouse_for_fleet(arguments.agvs, sizing);
  const auto layout = make_grid_warehouse(config);
  std::filesystem::create_directories(arguments.output_folder);
  write_layout_folder(layout, arguments.output_folder);
  // Counted in the layout: the door bands' doors are not in door_count.
  const auto doors = std::count_if(layout.nodes().begin(), layout.nodes().end(),
                                   [](const Node& n) { return n.kind == NodeKind::door; });
  fmt::print("grid warehouse for {} AGVs: {} x {} rack blocks, {} parks, {} doors, {} chargers, "
             "{} repair bays\n",
             arguments.agvs, config.block_rows, config.block_columns, config.park_count, doors,
             config.charger_count, config.repair_count);
  if (style == GridStyle::drive_through) {
    const auto capacity = grid_warehouse_capacity(config, sizing);
    const int band_doors = capacity.doors - config.door_count - config.north_door_count;
    const std::string in_bands =
        band_doors > 0 && config.band_door_count > 0
            ? fmt::format(" + {} in {} door band{}", band_doors, band_doors / config.band_door_count,
                          band_doors / config.band_door_count == 1 ? "" : "s")
            : std::string();
    fmt::print("sized for {} AGVs, about {:.0f} orders/h ({:.0f} per AGV; doors {} south + {} north{}, "
               "{:.0f} orders/h at {:g} visits/h each; {} narrow aisles, {:.0f} orders/h at {:g} rack "
               "visits/h each)\n",
               arguments.agvs, static_cast<double>(arguments.agvs) * sizing.orders_per_agv_hour,
               sizing.orders_per_agv_hour, config.door_count, config.north_door_count, in_bands,
               capacity.door_orders_per_hour, sizing.door_visits_per_hour, capacity.narrow_aisles,
               capacity.rack_orders_per_hour, sizing.aisle_visits_per_hour);
  }
  print_summary(arguments.output_folder, layout);
  return check_connectivity(layout, FleetStart::parks) ? kExitOk : kExitInvalidInput;
}

}  // namespace

void add_layout_commands(CLI::App& app, CommandActions& actions) {
  auto* layout = app.add_subcommand("layout", "Check, draw or generate a warehouse layout");
  layout->require_subcommand(1);

  // Arguments live on the heap, shared with the actions, because the parser
  // writes into them after this function has returned.
  auto checked = std::make_shared<ValidateArguments>();
  auto* validate_command = layout->add_subcommand(
      "validate", "Read a layout (and tasks), print a summary and the traps found; exit 0 only when it is valid");
  add_layout_arguments(*validate_command, checked->layout);
  validate_command
      ->add_option("--agvs", checked->agvs,
                   "Fleet size to check the tasks with, as simulate --agvs (default: one AGV per task, or the "
                   "highest agv column); with a .scen, also how many of its lines are read")
      ->check(positive_number());
  validate_command->add_flag("--strict", checked->strict,
                             "Trap warnings (dead ends, long one-lane runs, ...) make the layout INVALID");
  actions.push_back({validate_command, [checked] { return validate(*checked); }});

  auto drawn = std::make_shared<RenderArguments>();
  auto* render_command = layout->add_subcommand("render", "Draw a layout (and tasks) as an SVG map");
  add_layout_arguments(*render_command, drawn->layout);
  render_command->add_option("-o,--output", drawn->output_path, "SVG file to write")->required();
  // The upper bound keeps width and height finite and a map below a few
  // hundred thousand pixels for any layout within the coordinate limit.
  render_command->add_option("--scale", drawn->map.px_per_m, "Pixels per metre (at most 1000)")
      ->capture_default_str()
      ->check(positive_number())
      ->check(number_in(0.0, 1000.0));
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
  generate_command
      ->add_option("--style", generated->style,
                   "drive-through: doors on both main aisles, drive-through door, charger and repair bays, "
                   "rack slots in pockets, sized for the fleet's orders/h (docs/formats.md); compact: the "
                   "generator before, spurs and rack slots on the narrow aisles")
      ->check(CLI::IsMember({"drive-through", "compact"}))
      ->capture_default_str();
  actions.push_back({generate_command, [generated] { return generate(*generated); }});

  add_layout_exchange_commands(*layout, actions);
}

}  // namespace agvsim::cli
