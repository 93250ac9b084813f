// VDA LIF (Layout Interchange Format) files, versions 1.0.0 and 2.0.0: reading
// one layout of a LIF file as an agvsim layout, and writing an agvsim layout as
// LIF. docs/formats.md ("VDA LIF") says how nodes, edges, stations and actions
// map to agvsim's nodes, kinds, aisles and aliases, and what is left out.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

// A path that names a LIF file: its name ends in `.lif.json`.
bool is_lif_path(std::string_view path);

struct LifImportOptions {
  // The layoutId to import, or a layoutLevelId: every layout on that level
  // (sharing one origin) is imported as one. Empty: the file's only layout.
  std::string layout_id;
  // The vehicleTypeId (1.0.0) or `manufacturer.seriesName` (2.0.0) whose
  // properties apply. Empty: the only type the layout names.
  std::string robot_type;
  // Optional CSV `node,station,action,kind` (one of the first three per row):
  // node kinds the actions do not tell (docs/formats.md).
  std::string kinds_file;
  std::size_t max_file_bytes = std::size_t{256} << 20;
  // A trajectory may start or end this far from its edge's node.
  double trajectory_endpoint_tolerance_m = 0.05;
  LayoutLimits limits;
};

struct LifImport {
  Layout layout;
  std::string lif_version;              // as written in metaInformation
  std::vector<std::string> layout_ids;  // the LIF layouts imported
  std::string robot_type;               // the type whose properties were used
  std::size_t edges_read = 0;           // LIF edges usable by that type
  // What was left out or could not be used (cross-layout edges, parallel
  // edges, trajectories that miss their nodes, ...), at the file:line of the
  // JSON value with its pointer. The layout is valid without them.
  std::vector<Diagnostic> warnings;
  LayoutSourceLines lines;  // each node's and aisle's line in the LIF file
};

// Reads a LIF file; throws InputError with every problem found, each as
// `file:line: /json/pointer: what is wrong`.
LifImport import_lif_file(const std::string& path, const LifImportOptions& options = {});
// The same from text already read (`file` names it in diagnostics).
LifImport import_lif_text(std::string_view text, const std::string& file, const LifImportOptions& options = {});

enum class LifVersion { v1_0_0, v2_0_0 };
std::string_view to_string(LifVersion version);

struct LifExportOptions {
  LifVersion version = LifVersion::v1_0_0;
  std::string layout_id = "layout";       // layoutId (and 2.0.0 lifId)
  std::string project = "agvsim layout";  // projectIdentification
  std::string creator = "agvsim";
  std::string export_timestamp;  // ISO 8601 UTC; empty: now
};

// The LIF text of a layout: every node with its kind as actions, every aisle
// as one edge per direction, aliases as stations. Obstacles and the outline
// have no place in LIF and are left out.
std::string export_lif(const Layout& layout, const LifExportOptions& options = {});

// The agvsim robot type of exported files: vehicleTypeId `agvsim.agv` (1.0.0),
// manufacturer `agvsim`, seriesName `agv` (2.0.0).
inline constexpr std::string_view kLifRobotManufacturer = "agvsim";
inline constexpr std::string_view kLifRobotSeries = "agv";

}  // namespace agvsim
