// openTCS plant models (model XML versions 6.0.0 and 7.0.0): reading one as
// an agvsim layout, and writing an agvsim layout as one. docs/formats.md
// ("openTCS plant models") says how points, paths, locations, blocks and
// vehicles map to agvsim's nodes, kinds and aisles, and what is not enforced.
#pragma once

#include "agvsim/core/traffic_zone.hpp"
#include "agvsim/graph/layout.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

// A path that names an openTCS plant model: its name ends in `.xml`.
bool is_opentcs_path(std::string_view path);

struct OpenTcsImportOptions {
  // Optional CSV `point,location,type,kind` (one of the first three per row):
  // node kinds the model does not tell (docs/formats.md).
  std::string kinds_file;
  std::size_t max_file_bytes = std::size_t{256} << 20;
  LayoutLimits limits;
};

// A block: openTCS's rule for a group of points, paths and locations, as
// written in the model. OpenTcsImport::zones are the traffic zones the
// safety layer enforces for them (docs/formats.md, "openTCS plant models").
struct OpenTcsBlock {
  std::string name;
  std::string type;  // SINGLE_VEHICLE_ONLY or SAME_DIRECTION_ONLY
  std::vector<std::string> members;
  std::size_t line = 0;
};

// What the model's vehicles say about the fleet agvsim should simulate.
struct OpenTcsFleet {
  std::size_t vehicle_count = 0;
  // The first vehicle's energy levels as fractions: critical -> agvsim's
  // low_soc (charge after the current order), fully recharged -> target_soc.
  std::optional<double> low_soc, target_soc;
  std::optional<double> good_soc, sufficient_soc;  // no agvsim counterpart
  std::optional<double> max_speed_mps, max_reverse_speed_mps;
  bool vehicles_differ = false;  // other vehicles have other levels or speeds
};

struct OpenTcsImport {
  Layout layout;
  std::string model_version;  // as written in <model version=...>
  std::string model_name;
  std::size_t points = 0, paths = 0, locations = 0;
  std::vector<OpenTcsBlock> blocks;
  // The blocks as traffic zones, in the model's order: a point member is its
  // node, a path its aisle, a location the nodes of its linked points. A
  // block left with no member agvsim drives on gives no zone (a warning).
  std::vector<TrafficZone> zones;
  OpenTcsFleet fleet;
  // What was left out but leaves a valid layout (undrivable paths, locations
  // without links, a length shorter than the straight line), at the element's line.
  std::vector<Diagnostic> warnings;
  LayoutSourceLines lines;  // each node's and aisle's line in the model file
};

// Reads a plant model; throws InputError with every problem found, each as
// `file:line: <element name="...">: what is wrong`.
OpenTcsImport import_opentcs_file(const std::string& path, const OpenTcsImportOptions& options = {});
// The same from text already read (`file` names it in diagnostics).
OpenTcsImport import_opentcs_text(std::string_view text, const std::string& file,
                                  const OpenTcsImportOptions& options = {});

enum class OpenTcsVersion { v6_0_0, v7_0_0 };
std::string_view to_string(OpenTcsVersion version);

struct OpenTcsExportOptions {
  OpenTcsVersion version = OpenTcsVersion::v7_0_0;
  std::string model_name = "agvsim layout";
  // Written as <block> elements whose members are the zone's points and
  // paths, so that an import gives the same zones back.
  std::vector<TrafficZone> zones = {};
};

// The model XML of a layout: every node as a point, every aisle as one path,
// rack/door/charger/repair nodes and aliases as locations, the options'
// traffic zones as blocks. Obstacles and the outline have no place in a
// plant model and are left out.
std::string export_opentcs(const Layout& layout, const OpenTcsExportOptions& options = {});

// The properties agvsim writes where openTCS has no attribute, so that a
// re-import gives the same graph (docs/formats.md).
inline constexpr const char* kOpenTcsKindProperty = "agvsim:kind";        // point, location type
inline constexpr const char* kOpenTcsLanesProperty = "agvsim:lanes";      // path
inline constexpr const char* kOpenTcsSpeedProperty = "agvsim:maxSpeed";   // path: "none" = no limit
inline constexpr const char* kOpenTcsAliasProperty = "agvsim:alias";      // location: "false" = no alias
// maxVelocity written for an aisle without a speed limit: 100 m/s, faster
// than any AGV, so openTCS drives it at the vehicle's own speed.
inline constexpr long kOpenTcsUnlimitedVelocity_mmps = 100'000;

}  // namespace agvsim
