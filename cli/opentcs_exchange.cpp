// openTCS plant models in and out on the command line (opentcs_exchange.hpp).
#include "opentcs_exchange.hpp"

#include "atomic_write.hpp"
#include "command.hpp"

#include "agvsim/io/csv.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/opentcs_io.hpp"
#include "agvsim/io/zones_io.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <optional>
#include <utility>

namespace agvsim::cli {
namespace {

std::string kinds_summary(const Layout& layout) {
  std::string text;
  for (int k = 0; k < kNodeKindCount; ++k) {
    const auto kind = static_cast<NodeKind>(k);
    const auto count = layout.nodes_of_kind(kind).size();
    if (count > 0) text += fmt::format("{}{} {}", text.empty() ? "" : ", ", to_string(kind), count);
  }
  return text;
}

std::string optional_number(const std::optional<double>& value) {
  return value ? fmt::format("{}", *value) : std::string();
}

std::string blocks_csv(const OpenTcsImport& imported) {
  std::string text = "block,type,member\n";
  for (const auto& block : imported.blocks) {
    if (block.members.empty()) text += fmt::format("{},{},\n", csv_quoted(block.name), block.type);
    for (const auto& member : block.members) {
      text += fmt::format("{},{},{}\n", csv_quoted(block.name), block.type, csv_quoted(member));
    }
  }
  return text;
}

std::string vehicles_csv(const OpenTcsFleet& fleet) {
  std::string text = "vehicles,low_soc,target_soc,good_soc,sufficient_soc,max_speed_mps,max_reverse_speed_mps,differ\n";
  text += fmt::format("{},{},{},{},{},{},{},{}\n", fleet.vehicle_count, optional_number(fleet.low_soc),
                      optional_number(fleet.target_soc), optional_number(fleet.good_soc),
                      optional_number(fleet.sufficient_soc), optional_number(fleet.max_speed_mps),
                      optional_number(fleet.max_reverse_speed_mps), fleet.vehicles_differ ? "yes" : "no");
  return text;
}

}  // namespace

int import_opentcs_layout(const std::string& model_path, const std::string& output_folder,
                          const std::string& kinds_file, const LifOnlyOptions& lif_only) {
  for (const auto& [option, value] : {std::pair{"--layout-id", &lif_only.layout_id},
                                      std::pair{"--robot-type", &lif_only.robot_type}}) {
    if (value->empty()) continue;
    fmt::print(stderr, "agvsim: {} applies to LIF files only; {} is an openTCS plant model (one plant, no vehicle "
               "types): leave it out\n", option, model_path);
    return kExitUsage;
  }
  OpenTcsImportOptions options;
  options.kinds_file = kinds_file;
  const auto imported = import_opentcs_file(model_path, options);
  for (const auto& warning : imported.warnings) {
    fmt::print(stderr, "{}\n", format_diagnostic({warning.file, warning.line, "warning: " + warning.message}));
  }
  const Layout& layout = imported.layout;
  std::size_t one_way = 0;
  for (const auto& aisle : layout.aisles()) one_way += aisle.direction == AisleDirection::forward ? 1 : 0;
  write_layout_folder(layout, output_folder);
  const auto folder = std::filesystem::path(output_folder);
  write_file_atomically(folder / "opentcs_blocks.csv", blocks_csv(imported));
  if (imported.zones.empty()) {
    write_zones_file(layout, imported.zones, output_folder);  // removes a stale zones.csv
  } else {
    write_file_atomically(folder / kZonesFileName, zones_csv(layout, imported.zones));
  }
  write_file_atomically(folder / "opentcs_vehicles.csv", vehicles_csv(imported.fleet));
  fmt::print("imported {} (openTCS model {} '{}'): {} nodes ({}), {} aisles ({} two-way, {} one-way) from {} points, "
             "{} paths, {} locations{}\n",
             model_path, imported.model_version, imported.model_name, layout.node_count(), kinds_summary(layout),
             layout.aisle_count(), layout.aisle_count() - one_way, one_way, imported.points, imported.paths,
             imported.locations,
             imported.warnings.empty() ? "" : fmt::format("; {} warnings", imported.warnings.size()));
  const auto& fleet = imported.fleet;
  if (fleet.vehicle_count > 0) {
    std::string options_text = fmt::format("--agvs {}", fleet.vehicle_count);
    if (fleet.low_soc) options_text += fmt::format(" --low-soc {}", *fleet.low_soc);
    if (fleet.target_soc) options_text += fmt::format(" --target-soc {}", *fleet.target_soc);
    fmt::print("vehicles: {}{}; simulate a shift with them as: {}\n", fleet.vehicle_count,
               fleet.vehicles_differ ? " (with different levels or speeds: the first one's are used)" : "",
               options_text);
  }
  if (!imported.blocks.empty()) {
    std::size_t single = 0;
    for (const auto& zone : imported.zones) single += zone.rule == ZoneRule::single_vehicle ? 1 : 0;
    fmt::print("blocks: {}, as {} traffic zone{} in zones.csv ({} single_vehicle, {} same_direction) that the "
               "safety layer enforces; as written in opentcs_blocks.csv\n",
               imported.blocks.size(), imported.zones.size(), imported.zones.size() == 1 ? "" : "s", single,
               imported.zones.size() - single);
  }
  fmt::print("wrote {}\n", output_folder);
  return kExitOk;
}

int export_opentcs_layout(const std::string& layout_path, const std::string& version,
                          const std::string& output_path) {
  OpenTcsExportOptions options;
  // A folder's zones.csv (or a model's blocks) goes out as blocks.
  const auto layout = load_layout_with_zones(layout_path, options.zones);
  options.version = version == "6.0.0" ? OpenTcsVersion::v6_0_0 : OpenTcsVersion::v7_0_0;
  // The folder's name says which plant this is, as a model name should.
  auto name = std::filesystem::path(layout_path).lexically_normal().filename().string();
  if (name.empty()) name = std::filesystem::path(layout_path).lexically_normal().parent_path().filename().string();
  if (!name.empty()) options.model_name = name;
  write_file_atomically(output_path, export_opentcs(layout, options));
  std::size_t locations = 0;
  for (const auto& node : layout.nodes()) {
    const bool served = node.kind == NodeKind::rack || node.kind == NodeKind::door || node.kind == NodeKind::charger ||
                        node.kind == NodeKind::repair;
    locations += served ? 1 : 0;
  }
  fmt::print(status_stream_for(output_path), "wrote {} (openTCS model {} '{}'): {} points, {} paths, {} locations for rack, door, charger and repair "
             "nodes, aliases as locations\n",
             output_path, to_string(options.version), options.model_name, layout.node_count(), layout.aisle_count(),
             locations);
  if (!options.zones.empty()) {
    fmt::print(status_stream_for(output_path), "traffic zones: {} as blocks\n", options.zones.size());
  }
  if (!layout.obstacles().empty() || layout.has_explicit_outline()) {
    fmt::print(status_stream_for(output_path), "note: a plant model has no obstacles or outline: {} obstacles{} not exported\n",
               layout.obstacles().size(), layout.has_explicit_outline() ? " and the outline" : "");
  }
  return kExitOk;
}

}  // namespace agvsim::cli
