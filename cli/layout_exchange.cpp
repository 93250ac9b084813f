// `agvsim layout import FILE.lif.json -o DIR [--kinds FILE] [--layout-id ID] [--robot-type ID]`
// writes a VDA LIF layout as a layout folder; `agvsim layout export PATH
// --format lif [--lif-version 1.0.0|2.0.0] -o FILE` writes any layout agvsim
// reads as LIF (docs/formats.md, "VDA LIF").
#include "layout_exchange.hpp"

#include "atomic_write.hpp"
#include "opentcs_exchange.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/lif_io.hpp"
#include "agvsim/io/opentcs_io.hpp"
#include "agvsim/io/zones_io.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace agvsim::cli {
namespace {

struct ImportArguments {
  std::string lif_path;
  std::string output_folder;
  LifImportOptions options;
};

struct ExportArguments {
  std::string layout_path;
  std::string format;
  std::string lif_version = "1.0.0";
  std::string opentcs_version = "7.0.0";
  std::string output_path;
};

std::string kinds_summary(const Layout& layout) {
  std::string text;
  for (int k = 0; k < kNodeKindCount; ++k) {
    const auto kind = static_cast<NodeKind>(k);
    const auto count = layout.nodes_of_kind(kind).size();
    if (count == 0) continue;
    text += fmt::format("{}{} {}", text.empty() ? "" : ", ", to_string(kind), count);
  }
  return text;
}

int import_layout(const ImportArguments& arguments) {
  if (is_opentcs_path(arguments.lif_path)) {
    return import_opentcs_layout(arguments.lif_path, arguments.output_folder, arguments.options.kinds_file,
                                 {arguments.options.layout_id, arguments.options.robot_type});
  }
  const auto imported = import_lif_file(arguments.lif_path, arguments.options);
  for (const auto& warning : imported.warnings) {
    fmt::print(stderr, "{}\n", format_diagnostic({warning.file, warning.line, "warning: " + warning.message}));
  }
  const Layout& layout = imported.layout;
  std::size_t one_way = 0;
  for (const auto& aisle : layout.aisles()) one_way += aisle.direction == AisleDirection::forward ? 1 : 0;
  std::string layouts;
  for (const auto& id : imported.layout_ids) layouts += fmt::format("{}'{}'", layouts.empty() ? "" : ", ", id);
  write_layout_folder(layout, arguments.output_folder);
  fmt::print("imported {} (LIF {}, layout {}, robot type '{}'): {} nodes ({}), {} aisles ({} two-way, {} one-way) "
             "from {} edges{}\n",
             arguments.lif_path, imported.lif_version, layouts, imported.robot_type, layout.node_count(),
             kinds_summary(layout), layout.aisle_count(), layout.aisle_count() - one_way, one_way,
             imported.edges_read,
             imported.warnings.empty() ? "" : fmt::format("; {} warnings", imported.warnings.size()));
  fmt::print("wrote {}\n", arguments.output_folder);
  return kExitOk;
}

int export_layout(const ExportArguments& arguments) {
  if (arguments.format == "opentcs") {
    return export_opentcs_layout(arguments.layout_path, arguments.opentcs_version, arguments.output_path);
  }
  std::vector<TrafficZone> zones;  // only to say they are left out: LIF has no zones
  const auto layout = load_layout_with_zones(arguments.layout_path, zones);
  LifExportOptions options;
  options.version = arguments.lif_version == "2.0.0" ? LifVersion::v2_0_0 : LifVersion::v1_0_0;
  // The folder's name says which layout this is, as a layoutId should.
  auto name = std::filesystem::path(arguments.layout_path).lexically_normal().filename().string();
  if (name.empty()) name = std::filesystem::path(arguments.layout_path).lexically_normal().parent_path().filename().string();
  if (is_lif_path(name)) name.resize(name.size() - std::string_view(".lif.json").size());
  if (!name.empty()) options.layout_id = name;
  options.project = fmt::format("agvsim layout {}", arguments.layout_path);
  options.creator = fmt::format("agvsim {}", AGVSIM_VERSION);
  write_file_atomically(arguments.output_path, export_lif(layout, options));
  std::size_t edges = 0;
  for (const auto& aisle : layout.aisles()) edges += aisle.direction == AisleDirection::both ? 2 : 1;
  // With `-o -` the LIF document is standard output: what is said about it goes to stderr.
  std::FILE* status = status_stream_for(arguments.output_path);
  fmt::print(status, "wrote {} (LIF {}, layout '{}', robot type '{}.{}'): {} nodes, {} edges from {} aisles\n",
             arguments.output_path, to_string(options.version), options.layout_id, kLifRobotManufacturer,
             kLifRobotSeries, layout.node_count(), edges, layout.aisle_count());
  if (!layout.obstacles().empty() || layout.has_explicit_outline()) {
    fmt::print(status, "note: LIF has no obstacles or outline: {} obstacles{} not exported\n", layout.obstacles().size(),
               layout.has_explicit_outline() ? " and the outline" : "");
  }
  if (!zones.empty()) {
    fmt::print(stderr, "note: LIF has no traffic zones: {} zone{} of {} not exported (openTCS blocks keep them: "
               "--format opentcs)\n", zones.size(), zones.size() == 1 ? "" : "s", arguments.layout_path);
  }
  return kExitOk;
}

}  // namespace

void add_layout_exchange_commands(CLI::App& layout, CommandActions& actions) {
  auto imported = std::make_shared<ImportArguments>();
  auto* import_command =
      layout.add_subcommand("import", "Read a VDA LIF file (1.0.0 or 2.0.0) or an openTCS plant model (6.0.0 or 7.0.0) and write it as a layout folder");
  import_command->add_option("FILE", imported->lif_path, "LIF file (*.lif.json) or openTCS plant model (*.xml)")->required();
  import_command->add_option("-o,--output", imported->output_folder, "Layout folder to write")->required();
  import_command->add_option("--kinds", imported->options.kinds_file,
                             "LIF: CSV node,station,action,kind; openTCS: CSV point,location,type,kind: node kinds the file does not tell");
  import_command->add_option("--layout-id", imported->options.layout_id,
                             "layoutId (or layoutLevelId) to import (default: the file's only layout)");
  import_command->add_option("--robot-type", imported->options.robot_type,
                             "vehicleTypeId (1.0.0) or manufacturer.seriesName (2.0.0) whose properties apply "
                             "(default: the only one)");
  actions.push_back({import_command, [imported] { return import_layout(*imported); }});

  auto exported = std::make_shared<ExportArguments>();
  auto* export_command = layout.add_subcommand("export", "Write a layout in another tool's format");
  export_command->add_option("PATH", exported->layout_path, "Layout folder, MovingAI .map or LIF file")->required();
  // Further formats join "lif" here, each with its own options.
  export_command->add_option("--format", exported->format, "Format to write: lif (VDA LIF) or opentcs (openTCS plant model)")
      ->required()
      ->check(CLI::IsMember({"lif", "opentcs"}));
  export_command->add_option("--opentcs-version", exported->opentcs_version, "openTCS model version to write")
      ->capture_default_str()
      ->check(CLI::IsMember({"6.0.0", "7.0.0"}));
  export_command->add_option("--lif-version", exported->lif_version, "LIF version to write")
      ->capture_default_str()
      ->check(CLI::IsMember({"1.0.0", "2.0.0"}));
  export_command->add_option("-o,--output", exported->output_path, "File to write")->required();
  actions.push_back({export_command, [exported] { return export_layout(*exported); }});
}

}  // namespace agvsim::cli
