// Importing an openTCS plant model as an agvsim layout.
//
// Format: the openTCS plant model XML, versions 6.0.0 and 7.0.0, as defined
// by openTCS's schemas model-6.0.0.xsd and model-7.0.0.xsd
// (github.com/openTCS/opentcs, opentcs-common/src/main/resources/org/opentcs/
// util/persistence/) and read by its ModelParser: <point> (positions in mm,
// type HALT_POSITION or PARK_POSITION), <path> (sourcePoint,
// destinationPoint, length in mm, maxVelocity and maxReverseVelocity in
// mm/s), <locationType>, <location> with <link point=...>, <vehicle>,
// <block>. The mapping to agvsim (what is kept, what is ignored and why) is
// in docs/formats.md, "openTCS plant models".
//
// The model is checked as a whole: every problem is reported together, each
// as `file:line: <element name="...">: message`, and only a model without
// problems becomes a layout. Things agvsim cannot represent but that leave a
// valid layout (an undrivable path, a location without links) are warnings.
#include "agvsim/io/opentcs_io.hpp"

#include "opentcs_reader.hpp"

#include "agvsim/io/text_file.hpp"

#include "id_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

namespace agvsim {
namespace opentcs {

LineIndex::LineIndex(std::string_view text) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') line_starts_.push_back(i + 1);
  }
}

std::size_t LineIndex::line_of(std::ptrdiff_t offset) const {
  if (offset < 0) return 0;
  const auto after = std::upper_bound(line_starts_.begin(), line_starts_.end(), static_cast<std::size_t>(offset));
  return static_cast<std::size_t>(after - line_starts_.begin());
}

void Reading::error(const pugi::xml_node& element, const std::string& message) {
  errors.add(file, line(element), fmt::format("{}: {}", describe(element), message));
}

void Reading::warning(const pugi::xml_node& element, const std::string& message) {
  warnings.push_back({file, line(element), fmt::format("{}: {}", describe(element), message)});
}

namespace {
std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20U || byte == 0x7FU) out += fmt::format("\\u{:04X}", byte);
    else out += c;
  }
  return out;
}
}  // namespace

std::string describe(const pugi::xml_node& element) {
  const auto name = element.attribute("name");
  if (name) return fmt::format("<{} name=\"{}\">", element.name(), printable(name.value()));
  if (const auto point = element.attribute("point")) {
    return fmt::format("<{} point=\"{}\">", element.name(), printable(point.value()));
  }
  return fmt::format("<{}>", element.name());
}

std::optional<std::string> text_attribute(Reading& reading, const pugi::xml_node& element, const char* name,
                                          bool required) {
  const auto attribute = element.attribute(name);
  if (!attribute) {
    if (required) reading.error(element, fmt::format("attribute '{}' is missing", name));
    return std::nullopt;
  }
  if (required && *attribute.value() == '\0') {
    reading.error(element, fmt::format("attribute '{}' is empty", name));
    return std::nullopt;
  }
  // Names become node ids and aliases, shown in every output: the CSV
  // readers' rule (id_text.hpp) holds for them too.
  if (std::string_view(name) == "name") {
    const std::string_view value = attribute.value();
    if (const auto position = first_control_character(value)) {
      reading.error(element, fmt::format("the name holds a control character (U+{:04X})",
                                         static_cast<unsigned char>(value[*position])));
      return std::nullopt;
    }
  }
  return std::string(attribute.value());
}

std::optional<double> number_attribute(Reading& reading, const pugi::xml_node& element, const char* name,
                                       bool required) {
  const auto text = text_attribute(reading, element, name, required);
  if (!text) return std::nullopt;
  double value = 0.0;
  const char* end = text->data() + text->size();
  const auto [stop, ec] = std::from_chars(text->data(), end, value);
  if (ec != std::errc{} || stop != end || !std::isfinite(value)) {
    reading.error(element, fmt::format("{} '{}' is not a finite number", name, *text));
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> property(const pugi::xml_node& element, const char* name) {
  for (const auto& p : element.children("property")) {
    if (std::string_view(p.attribute("name").value()) == name) return std::string(p.attribute("value").value());
  }
  return std::nullopt;
}

}  // namespace opentcs

namespace {

using opentcs::Reading;

// Division, not multiplication by 1e-3: 3500 / 1000.0 is exactly the double
// 3.5 a layout folder writes, so a plant exported by agvsim comes back the same.
double metres(double millimetres) { return millimetres / 1000.0; }

void read_points(Reading& reading, const pugi::xml_node& model) {
  for (const auto& element : model.children("point")) {
    const auto name = text_attribute(reading, element, "name", true);
    const auto x_mm = number_attribute(reading, element, "positionX", true);
    const auto y_mm = number_attribute(reading, element, "positionY", true);
    const auto type = text_attribute(reading, element, "type", true);
    opentcs::PointDraft draft;
    draft.line = reading.line(element);
    bool ok = name && x_mm && y_mm && type;
    for (const auto* coordinate : {&x_mm, &y_mm}) {
      if (*coordinate && std::abs(metres(**coordinate)) > kMaxCoordinate_m) {
        reading.error(element, fmt::format("position {} mm is farther than {:g} m from the origin, agvsim's limit",
                                           **coordinate, kMaxCoordinate_m));
        ok = false;
      }
    }
    if (type && *type != "HALT_POSITION" && *type != "PARK_POSITION") {
      reading.error(element, fmt::format("type '{}' is neither HALT_POSITION nor PARK_POSITION", *type));
      ok = false;
    }
    if (const auto kind = opentcs::property(element, kOpenTcsKindProperty)) {
      draft.kind_property = opentcs::kind_named(*kind);
      if (!draft.kind_property) reading.error(element, fmt::format("{} '{}' is not an agvsim node kind", kOpenTcsKindProperty, *kind));
    }
    if (name && reading.point_by_name.contains(*name)) {
      reading.error(element, fmt::format("duplicate point name '{}' (first on line {})", *name,
                                         reading.points[reading.point_by_name.at(*name)].line));
      continue;
    }
    if (!ok) continue;
    draft.name = *name;
    draft.position = {metres(*x_mm), metres(*y_mm)};
    draft.park = *type == "PARK_POSITION";
    reading.point_by_name.emplace(*name, reading.points.size());
    reading.points.push_back(std::move(draft));
  }
}

// One path, in the direction(s) it may be driven.
struct PathDraft {
  std::string name;
  std::size_t line = 0;
  NodeIndex source = kNoNode, destination = kNoNode;
  double length_m = 0.0;
  double forward_mps = 0.0, reverse_mps = 0.0;  // 0: not that way
  bool unlimited = false;                        // agvsim:maxSpeed none
  int lanes = 1;
};

std::optional<PathDraft> read_path(Reading& reading, const pugi::xml_node& element) {
  PathDraft path;
  const auto name = text_attribute(reading, element, "name", true);
  const auto source = text_attribute(reading, element, "sourcePoint", true);
  const auto destination = text_attribute(reading, element, "destinationPoint", true);
  const auto length_mm = number_attribute(reading, element, "length", false);
  const auto forward = number_attribute(reading, element, "maxVelocity", true);
  const auto reverse = number_attribute(reading, element, "maxReverseVelocity", true);
  path.line = reading.line(element);
  bool ok = name && source && destination && forward && reverse;
  if (name && !reading.path_line.emplace(*name, path.line).second) {
    reading.error(element, fmt::format("duplicate path name '{}' (first on line {})", *name, reading.path_line.at(*name)));
    ok = false;
  }
  for (const auto& [attribute, point] : {std::pair{"sourcePoint", &source}, std::pair{"destinationPoint", &destination}}) {
    if (*point && !reading.point_by_name.contains(**point)) {
      reading.error(element, fmt::format("{} '{}' is not a point of the model", attribute, **point));
      ok = false;
    }
  }
  if (source && destination && *source == *destination) {
    reading.error(element, fmt::format("sourcePoint and destinationPoint are both '{}'", *source));
    ok = false;
  }
  for (const auto& [attribute, value] : {std::pair{"length", &length_mm}, std::pair{"maxVelocity", &forward},
                                         std::pair{"maxReverseVelocity", &reverse}}) {
    if (*value && **value < 0.0) {
      reading.error(element, fmt::format("{} must not be negative, got {}", attribute, **value));
      ok = false;
    }
  }
  if (const auto lanes = opentcs::property(element, kOpenTcsLanesProperty)) {
    const auto [end, ec] = std::from_chars(lanes->data(), lanes->data() + lanes->size(), path.lanes);
    if (ec != std::errc{} || end != lanes->data() + lanes->size() || path.lanes < 1) {
      reading.error(element, fmt::format("{} '{}' is not a whole number >= 1", kOpenTcsLanesProperty, *lanes));
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  path.name = *name;
  path.source = static_cast<NodeIndex>(reading.point_by_name.at(*source));
  path.destination = static_cast<NodeIndex>(reading.point_by_name.at(*destination));
  reading.path_ends.emplace(path.name, std::pair{path.source, path.destination});
  path.forward_mps = metres(*forward);
  path.reverse_mps = metres(*reverse);
  path.unlimited = opentcs::property(element, kOpenTcsSpeedProperty) == std::optional<std::string>("none");
  const double straight_m =
      distance_m(reading.points[path.source].position, reading.points[path.destination].position);
  const double tolerance_m = reading.options->limits.length_tolerance_m;
  if (!length_mm || *length_mm == 0.0) {
    if (straight_m <= 0.0) {
      reading.error(element, fmt::format("points '{}' and '{}' are at the same position: give a positive length",
                                         *source, *destination));
      return std::nullopt;
    }
    path.length_m = straight_m;
  } else if (std::abs(metres(*length_mm) - straight_m) <= tolerance_m) {
    // openTCS writes whole millimetres: within that rounding the path is the straight line.
    path.length_m = straight_m;
  } else if (metres(*length_mm) < straight_m) {
    reading.warning(element, fmt::format("length {} mm is shorter than the straight line of {:.0f} mm between '{}' "
                                         "and '{}': the straight line is used",
                                         *length_mm, straight_m * 1000.0, *source, *destination));
    path.length_m = straight_m;
  } else {
    path.length_m = metres(*length_mm);
  }
  // A lock is an operator's state saved with the model, not part of the plant.
  if (std::string_view(element.attribute("locked").value()) == "true") {
    reading.warning(element, "locked: openTCS routes no vehicle over it until it is unlocked; agvsim imports it as "
                             "an ordinary aisle");
  }
  if (path.forward_mps == 0.0 && path.reverse_mps == 0.0) {
    reading.warning(element, "maxVelocity and maxReverseVelocity are both 0: no vehicle may drive it, it is left out");
    return std::nullopt;
  }
  return path;
}

struct AisleDraft {
  Aisle aisle;
  std::size_t line = 0;
};

struct OneWay {
  NodeIndex from = kNoNode, to = kNoNode;
  const PathDraft* path = nullptr;
  double speed_mps = kNoSpeedLimit;
};

double speed_limit(const PathDraft& path, double velocity_mps) { return path.unlimited ? kNoSpeedLimit : velocity_mps; }

// A path that may be driven both ways is one two-way aisle (one lane shared
// by both directions, as openTCS allocates one path to one vehicle). Two
// one-way paths between the same points that are alike in length, speed and
// lanes are one two-way aisle too; otherwise each is a one-way aisle.
// agvsim keeps one aisle per direction between two points, so further
// paths are left out.
std::vector<AisleDraft> paths_to_aisles(Reading& reading, const std::vector<PathDraft>& paths) {
  std::map<std::pair<NodeIndex, NodeIndex>, std::vector<const PathDraft*>> by_pair;
  std::vector<std::pair<NodeIndex, NodeIndex>> order;
  for (const auto& path : paths) {
    const auto key = std::minmax(path.source, path.destination);
    auto& list = by_pair[{key.first, key.second}];
    if (list.empty()) order.emplace_back(key.first, key.second);
    list.push_back(&path);
  }
  std::vector<AisleDraft> aisles;
  const double tolerance_m = reading.options->limits.length_tolerance_m;
  for (const auto& key : order) {
    std::vector<OneWay> one_ways;
    std::map<std::pair<NodeIndex, NodeIndex>, const PathDraft*> taken;
    const auto leave_out = [&](const PathDraft& path, const PathDraft& first) {
      reading.warnings.push_back({reading.file, path.line,
                                  fmt::format("<path name=\"{}\">: a second path between '{}' and '{}' in the same "
                                              "direction (the first is '{}'): agvsim keeps one aisle per direction, "
                                              "this one is left out",
                                              path.name, reading.points[key.first].name,
                                              reading.points[key.second].name, first.name)});
    };
    for (const PathDraft* path : by_pair[key]) {
      const std::pair<NodeIndex, NodeIndex> forward{path->source, path->destination}, reverse{path->destination, path->source};
      const bool ahead = path->forward_mps > 0.0, back = path->reverse_mps > 0.0;
      const PathDraft* clash = nullptr;
      if (ahead && taken.contains(forward)) clash = taken.at(forward);
      if (back && taken.contains(reverse)) clash = taken.at(reverse);
      if (clash != nullptr) {
        leave_out(*path, *clash);
        continue;
      }
      if (ahead) taken[forward] = path;
      if (back) taken[reverse] = path;
      if (ahead && back) {
        Aisle aisle{path->source, path->destination, path->length_m, AisleDirection::both,
                    speed_limit(*path, std::min(path->forward_mps, path->reverse_mps)), path->lanes};
        if (path->forward_mps != path->reverse_mps && !path->unlimited) {
          reading.warnings.push_back({reading.file, path->line,
                                      fmt::format("<path name=\"{}\">: maxVelocity {} and maxReverseVelocity {} mm/s "
                                                  "differ: agvsim has one speed limit per aisle, the lower is used",
                                                  path->name, path->forward_mps * 1e3, path->reverse_mps * 1e3)});
        }
        aisles.push_back({aisle, path->line});
      } else if (ahead) {
        one_ways.push_back({path->source, path->destination, path, speed_limit(*path, path->forward_mps)});
      } else {
        one_ways.push_back({path->destination, path->source, path, speed_limit(*path, path->reverse_mps)});
      }
    }
    const auto alike = [&](const OneWay& a, const OneWay& b) {
      return a.from == b.to && std::abs(a.path->length_m - b.path->length_m) <= tolerance_m &&
             a.speed_mps == b.speed_mps && a.path->lanes == b.path->lanes;
    };
    if (one_ways.size() == 2 && alike(one_ways[0], one_ways[1])) {
      const auto& first = one_ways[0];
      aisles.push_back({{first.from, first.to, first.path->length_m, AisleDirection::both, first.speed_mps,
                         first.path->lanes},
                        first.path->line});
      continue;
    }
    for (const auto& one : one_ways) {
      aisles.push_back(
          {{one.from, one.to, one.path->length_m, AisleDirection::forward, one.speed_mps, one.path->lanes}, one.path->line});
    }
  }
  return aisles;
}

[[noreturn]] void throw_errors(Reading& reading) {
  reading.errors.throw_if_any();
  throw InputError(reading.file, 0, "cannot be imported");  // unreachable: only called with errors
}

}  // namespace

bool is_opentcs_path(std::string_view path) { return path.ends_with(".xml"); }

OpenTcsImport import_opentcs_text(std::string_view text, const std::string& file, const OpenTcsImportOptions& options) {
  pugi::xml_document document;
  const auto parsed = document.load_buffer(text.data(), text.size(), pugi::parse_default, pugi::encoding_utf8);
  Reading reading(file, text, options);
  if (!parsed) {
    throw InputError(file, reading.lines.line_of(parsed.offset), fmt::format("not valid XML: {}", parsed.description()));
  }
  const auto model = document.child("model");
  if (!model) {
    const auto root = document.document_element();
    throw InputError(file, reading.line(root),
                     fmt::format("the root element is <{}>, not <model>: not an openTCS plant model", root.name()));
  }
  const auto version = text_attribute(reading, model, "version", true);
  if (!version) throw_errors(reading);
  if (*version != "6.0.0" && *version != "7.0.0") {
    reading.error(model, fmt::format("model version '{}' is not supported (6.0.0 and 7.0.0 are)", *version));
    throw_errors(reading);
  }
  if (!options.kinds_file.empty()) opentcs::read_kind_rules(reading, options.kinds_file);
  read_points(reading, model);
  std::vector<PathDraft> paths;
  std::size_t path_count = 0;
  for (const auto& element : model.children("path")) {
    ++path_count;
    if (auto path = read_path(reading, element)) paths.push_back(std::move(*path));
  }
  opentcs::read_locations(reading, model);
  OpenTcsImport result;
  result.blocks = opentcs::read_blocks(reading, model);
  result.fleet = opentcs::read_vehicles(reading, model);
  const auto aisles = paths_to_aisles(reading, paths);
  const auto& limits = options.limits;
  if (reading.points.size() > limits.max_nodes || aisles.size() > limits.max_aisles) {
    reading.errors.add(file, reading.line(model), fmt::format("{} points and {} aisles, more than the limits of {} and {}",
                                                              reading.points.size(), aisles.size(), limits.max_nodes,
                                                              limits.max_aisles));
  }
  if (!reading.errors.empty()) throw_errors(reading);
  for (const auto& point : reading.points) {
    result.layout.add_node({point.name, opentcs::decide_kind(point, reading.kinds), point.position, point.aliases});
    result.lines.node_line.push_back(point.line);
  }
  for (const auto& draft : aisles) {
    result.layout.add_aisle(draft.aisle);
    result.lines.aisle_line.push_back(draft.line);
  }
  result.zones = opentcs::zones_of_blocks(reading, result.blocks, result.layout);
  result.lines.nodes_file = result.lines.edges_file = file;
  result.model_version = *version;
  result.model_name = model.attribute("name").value();
  result.points = reading.points.size();
  result.paths = path_count;
  result.locations = reading.locations;
  std::stable_sort(reading.warnings.begin(), reading.warnings.end(),
            [](const Diagnostic& a, const Diagnostic& b) { return a.line < b.line; });
  result.warnings = std::move(reading.warnings);
  return result;
}

OpenTcsImport import_opentcs_file(const std::string& path, const OpenTcsImportOptions& options) {
  const std::string text = read_text_file(path, options.max_file_bytes);
  return import_opentcs_text(text, path, options);
}

}  // namespace agvsim
