// The parts of the openTCS importer (opentcs_import.cpp: the document, points
// and paths as aisles; opentcs_elements.cpp: locations and node kinds, blocks,
// vehicles, the --kinds file). Internal to agvsim_io.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/opentcs_io.hpp"

#include <pugixml.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace agvsim::opentcs {

// Line numbers of the model text, for pugixml's byte offsets.
class LineIndex {
 public:
  explicit LineIndex(std::string_view text);
  std::size_t line_of(std::ptrdiff_t offset) const;  // 1-based

 private:
  std::vector<std::size_t> line_starts_;
};

struct PointDraft {
  std::string name;
  Point position;
  bool park = false;                      // PARK_POSITION
  std::optional<NodeKind> kind_property;  // agvsim:kind
  std::size_t line = 0;
  // From the locations linked to the point (opentcs_elements.cpp).
  std::vector<NodeKind> kinds_from_file, kinds_from_locations;
  std::vector<std::string> aliases;
};

// The `--kinds FILE` table: point name, location name or location type -> kind.
struct KindRules {
  std::unordered_map<std::string, NodeKind> by_point, by_location, by_type;
};

// Everything read from a model on the way to an agvsim layout.
struct Reading {
  std::string file;
  const OpenTcsImportOptions* options = nullptr;
  LineIndex lines;
  DiagnosticSink errors;
  std::vector<Diagnostic> warnings;
  std::vector<PointDraft> points;
  std::unordered_map<std::string, std::size_t> point_by_name;
  std::unordered_map<std::string, std::size_t> path_line, location_line;  // by name
  // Each path's source and destination point, each location's linked
  // points (indices into `points`, the nodes they become), for the blocks.
  std::unordered_map<std::string, std::pair<NodeIndex, NodeIndex>> path_ends;
  std::unordered_map<std::string, std::vector<NodeIndex>> location_points;
  KindRules kinds;
  std::size_t locations = 0;

  Reading(std::string file_name, std::string_view text, const OpenTcsImportOptions& import_options)
      : file(std::move(file_name)), options(&import_options), lines(text) {}

  std::size_t line(const pugi::xml_node& element) const { return lines.line_of(element.offset_debug()); }
  void error(const pugi::xml_node& element, const std::string& message);
  void warning(const pugi::xml_node& element, const std::string& message);
};

// `<path name="P12">`, as diagnostics name an element (a control character
// in the name shown as \u0007, never written out).
std::string describe(const pugi::xml_node& element);

// A required (or optional) string attribute; a missing required one is an error.
std::optional<std::string> text_attribute(Reading& reading, const pugi::xml_node& element, const char* name,
                                          bool required);
// A finite number attribute; a missing required one or a non-number is an error.
std::optional<double> number_attribute(Reading& reading, const pugi::xml_node& element, const char* name,
                                       bool required);
// The value of <property name="..." value="..."/> under the element, if any.
std::optional<std::string> property(const pugi::xml_node& element, const char* name);

// Reads a kind name as agvsim writes it ("rack", "door", ...), any case.
std::optional<NodeKind> kind_named(std::string_view text);
// Among candidates, the first of charger, repair, park, door, rack, halt.
NodeKind strongest(const std::vector<NodeKind>& candidates);

// Reads `point,location,type,kind` rows into reading.kinds; problems are errors at their line.
void read_kind_rules(Reading& reading, const std::string& path);
// Location types and locations: kind evidence and aliases of the linked points.
void read_locations(Reading& reading, const pugi::xml_node& model);
std::vector<OpenTcsBlock> read_blocks(Reading& reading, const pugi::xml_node& model);
// The blocks as traffic zones of the layout built from the model; members
// that became nothing agvsim drives on are warnings.
std::vector<TrafficZone> zones_of_blocks(Reading& reading, const std::vector<OpenTcsBlock>& blocks,
                                         const Layout& layout);
OpenTcsFleet read_vehicles(Reading& reading, const pugi::xml_node& model);

// The kind of a point: the --kinds file, its agvsim:kind property, its
// locations' types, its point type (docs/formats.md, "Node kinds").
NodeKind decide_kind(const PointDraft& point, const KindRules& rules);

}  // namespace agvsim::opentcs
