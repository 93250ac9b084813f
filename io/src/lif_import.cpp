// Importing a VDA LIF file as an agvsim layout.
//
// Specification: VDMA, "LIF - Layout Interchange Format", version 1.0.0
// (September 2023), and its JSON schema; version 2.0.0 (draft, 2026) as
// published by the Intralogistics-2X-LIF/Layout-Interchange-Format project:
// layouts under `origins`, `mobileRobotType{Node,Edge}Properties` with
// `mobileRobotTypes: [{manufacturer, seriesName}]`, `maximumSpeed`,
// `requiredActions`/`feasibleActions`/`forbiddenActionTypes`. The mapping to
// agvsim (what is kept, what is ignored and why) is in docs/formats.md, "VDA LIF".
//
// The file is checked as a whole: every problem is reported together, each as
// `file:line: /json/pointer: message`, and only a file without problems
// becomes a layout. Things agvsim cannot represent but that leave a valid
// layout (an edge to another level, a second edge between two nodes in one
// direction) are warnings.
#include "agvsim/io/lif_io.hpp"

#include "lif_reader.hpp"

#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

namespace agvsim {
namespace {

using lif::Json;
using lif::pointer_child;
using lif::Reading;

[[noreturn]] void throw_errors(const Reading& reading, const std::string& file, std::string_view text,
                               std::vector<Diagnostic> more = {}) {
  DiagnosticSink sink;
  for (auto& d : reading.check.error_diagnostics(file, text)) sink.add(d.file, d.line, d.message);
  for (auto& d : more) sink.add(d.file, d.line, d.message);
  sink.throw_if_any();
  throw InputError(file, 0, "cannot be imported");  // unreachable: only called with errors
}

// The major version of "1.0.0" / "0.11.0" / "2.0.0"; nullopt when malformed.
std::optional<int> major_version(const std::string& version) {
  int major = 0;
  const auto [end, ec] = std::from_chars(version.data(), version.data() + version.size(), major);
  if (ec != std::errc{} || end == version.data() || (end != version.data() + version.size() && *end != '.')) {
    return std::nullopt;
  }
  return major;
}

void add_layout(Reading& reading, const Json& layout, const std::string& at, const std::string& origin) {
  if (!reading.check.expect_object(layout, at)) return;
  const auto id = reading.check.id(layout, at, "layoutId", true);
  const auto level = reading.check.id(layout, at, "layoutLevelId", false);
  if (id) reading.layouts.push_back({&layout, at, *id, level.value_or(""), origin});
}

// 1.0.0: /layouts/i; 2.0.0: /origins/o/layouts/i.
void list_layouts(Reading& reading, const Json& document) {
  auto& check = reading.check;
  if (!reading.format.v2) {
    if (const Json* layouts = check.array(document, "", "layouts", true)) {
      for (std::size_t l = 0; l < layouts->size(); ++l)
        add_layout(reading, (*layouts)[l], pointer_child("/layouts", l), "");
    }
    return;
  }
  const Json* origins = check.array(document, "", "origins", true);
  if (origins == nullptr) return;
  for (std::size_t o = 0; o < origins->size(); ++o) {
    const std::string at = pointer_child("/origins", o);
    if (!check.expect_object((*origins)[o], at)) continue;
    const auto origin = check.id((*origins)[o], at, "originId", true);
    const Json* layouts = check.array((*origins)[o], at, "layouts", true);
    if (!origin || layouts == nullptr) continue;
    for (std::size_t l = 0; l < layouts->size(); ++l) {
      add_layout(reading, (*layouts)[l], pointer_child(pointer_child(at, "layouts"), l), *origin);
    }
  }
}

std::string layout_list(const Reading& reading) {
  std::string text;
  for (const auto& layout : reading.layouts) {
    if (!text.empty()) text += ", ";
    text += fmt::format("'{}'", layout.id);
    std::string detail;
    if (!layout.level.empty()) detail = fmt::format("level '{}'", layout.level);
    if (!layout.origin.empty()) detail += fmt::format("{}origin '{}'", detail.empty() ? "" : ", ", layout.origin);
    if (!detail.empty()) text += " (" + detail + ")";
  }
  return text;
}

// A layoutId, or a layoutLevelId whose layouts share one origin (one
// coordinate frame, so their nodes may be drawn and driven together).
void choose_layouts(Reading& reading) {
  const std::string& wanted = reading.options->layout_id;
  const std::string list_at = reading.format.v2 ? "/origins" : "/layouts";
  if (reading.layouts.empty()) {
    reading.check.error(list_at, "the file has no layout");
    return;
  }
  if (wanted.empty()) {
    if (reading.layouts.size() == 1) {
      reading.chosen = {0};
    } else {
      reading.check.error(list_at, fmt::format("{} layouts: {}; choose one with --layout-id (agvsim layout import)",
                                               reading.layouts.size(), layout_list(reading)));
    }
    return;
  }
  for (std::size_t l = 0; l < reading.layouts.size(); ++l) {
    if (reading.layouts[l].id == wanted) reading.chosen.push_back(l);
  }
  if (reading.chosen.size() > 1) {
    reading.check.error(list_at, fmt::format("layoutId '{}' is used by {} layouts", wanted, reading.chosen.size()));
    return;
  }
  if (!reading.chosen.empty()) return;
  for (std::size_t l = 0; l < reading.layouts.size(); ++l) {
    if (reading.layouts[l].level == wanted) reading.chosen.push_back(l);
  }
  if (reading.chosen.empty()) {
    reading.check.error(list_at, fmt::format("no layout or level '{}'; the file has {}", wanted, layout_list(reading)));
    return;
  }
  for (const std::size_t l : reading.chosen) {
    const auto& first = reading.layouts[reading.chosen.front()];
    if (reading.layouts[l].origin != first.origin) {
      reading.check.error(reading.layouts[l].pointer,
                          fmt::format("level '{}' has layouts under origins '{}' and '{}', whose coordinates do not "
                                      "share a frame: choose one layout by its layoutId",
                                      wanted, first.origin, reading.layouts[l].origin));
      return;
    }
  }
}

void choose_robot_type(Reading& reading) {
  const auto types = lif::robot_types_named(reading);
  const std::string& wanted = reading.options->robot_type;
  std::string list;
  for (const auto& t : types) list += fmt::format("{}'{}'", list.empty() ? "" : ", ", t);
  const std::string at = reading.layouts[reading.chosen.front()].pointer;
  if (!wanted.empty()) {
    if (std::find(types.begin(), types.end(), wanted) != types.end()) {
      reading.robot_type = wanted;
    } else {
      reading.check.error(at, fmt::format("no properties for robot type '{}'; the layout names {}", wanted,
                                          types.empty() ? "none" : list));
    }
  } else if (types.size() == 1) {
    reading.robot_type = types.front();
  } else if (types.empty()) {
    reading.check.error(at, "no node or edge names a robot type");
  } else {
    reading.check.error(
        at, fmt::format("{} robot types: {}; choose one with --robot-type (agvsim layout import)", types.size(), list));
  }
}

bool same_aisle(const lif::EdgeDraft& a, const lif::EdgeDraft& b, double tolerance_m) {
  return std::abs(a.length_m - b.length_m) <= tolerance_m && a.max_speed_mps == b.max_speed_mps && a.lanes == b.lanes;
}

struct AisleDraft {
  Aisle aisle;
  std::string pointer;  // of its (first) edge
};

// Opposite edges alike in length, speed and lanes make one two-way aisle;
// an edge without such a partner is a one-way aisle. agvsim keeps one aisle
// per direction between two nodes, so further parallel edges are left out.
std::vector<AisleDraft> pair_edges(Reading& reading) {
  std::map<std::pair<NodeIndex, NodeIndex>, std::vector<std::size_t>> by_pair;
  std::vector<std::pair<NodeIndex, NodeIndex>> order;
  for (std::size_t e = 0; e < reading.edges.size(); ++e) {
    const auto& edge = reading.edges[e];
    const auto key = std::minmax(edge.from, edge.to);
    auto& list = by_pair[{key.first, key.second}];
    if (list.empty()) order.emplace_back(key.first, key.second);
    list.push_back(e);
  }
  std::vector<AisleDraft> aisles;
  for (const auto& key : order) {
    const auto& list = by_pair[key];
    const NodeIndex a = reading.edges[list.front()].from;
    std::optional<std::size_t> forward, backward;
    for (const std::size_t e : list) {
      auto& kept = reading.edges[e].from == a ? forward : backward;
      if (!kept) {
        kept = e;
        continue;
      }
      const auto& first = reading.edges[*kept];
      reading.check.warning(reading.edges[e].pointer,
                            fmt::format("edge '{}' is a second edge from '{}' to '{}' (the first is '{}'): agvsim "
                                        "keeps one aisle per direction, this one is left out",
                                        reading.edges[e].id, reading.nodes[reading.imported[first.from]].id,
                                        reading.nodes[reading.imported[first.to]].id, first.id));
    }
    const auto one_way = [&](std::size_t e) {
      const auto& edge = reading.edges[e];
      aisles.push_back(
          {{edge.from, edge.to, edge.length_m, AisleDirection::forward, edge.max_speed_mps, edge.lanes}, edge.pointer});
    };
    const double tolerance_m = reading.options->limits.length_tolerance_m;
    if (forward && backward && same_aisle(reading.edges[*forward], reading.edges[*backward], tolerance_m)) {
      const auto& edge = reading.edges[*forward];
      aisles.push_back(
          {{edge.from, edge.to, edge.length_m, AisleDirection::both, edge.max_speed_mps, edge.lanes}, edge.pointer});
    } else {
      if (forward) one_way(*forward);
      if (backward) one_way(*backward);
    }
  }
  return aisles;
}

LifImport build(Reading& reading, const lif::KindRules& rules, const std::string& file, std::string_view text) {
  const auto aisles = pair_edges(reading);
  LifImport result;
  const auto& limits = reading.options->limits;
  if (reading.imported.size() > limits.max_nodes || aisles.size() > limits.max_aisles) {
    reading.check.error("", fmt::format("{} nodes and {} aisles, more than the limits of {} and {}",
                                        reading.imported.size(), aisles.size(), limits.max_nodes, limits.max_aisles));
    throw_errors(reading, file, text);
  }
  std::vector<std::string> pointers;
  for (const std::size_t n : reading.imported) {
    const auto& draft = reading.nodes[n];
    lif::NodeKindEvidence evidence{draft.id, draft.actions, draft.station_ids, draft.station_types};
    result.layout.add_node({draft.id, lif::decide_node_kind(evidence, rules), draft.position, draft.aliases});
    pointers.push_back(draft.pointer);
  }
  for (const auto& draft : aisles) {
    result.layout.add_aisle(draft.aisle);
    pointers.push_back(draft.pointer);
  }
  const auto lines = lif::pointer_lines(text, pointers);
  result.lines.nodes_file = result.lines.edges_file = file;
  for (std::size_t p = 0; p < pointers.size(); ++p) {
    auto& target = p < reading.imported.size() ? result.lines.node_line : result.lines.aisle_line;
    target.push_back(lines.contains(pointers[p]) ? lines.at(pointers[p]) : 0);
  }
  for (const std::size_t l : reading.chosen) result.layout_ids.push_back(reading.layouts[l].id);
  result.robot_type = reading.robot_type;
  result.edges_read = reading.edges.size();
  result.warnings = reading.check.warning_diagnostics(file, text);
  return result;
}

}  // namespace

bool is_lif_path(std::string_view path) { return path.ends_with(".lif.json"); }

LifImport import_lif_text(std::string_view text, const std::string& file, const LifImportOptions& options) {
  Json document;
  try {
    document = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    const auto upto = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const auto line =
        static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(upto), '\n')) + 1;
    throw InputError(file, line, fmt::format("not valid JSON: {}", e.what()));
  }
  Reading reading;
  reading.options = &options;
  if (!reading.check.expect_object(document, "")) throw_errors(reading, file, text);
  const Json* meta = reading.check.object(document, "", "metaInformation", true);
  const auto version = meta ? reading.check.string(*meta, "/metaInformation", "lifVersion", true) : std::nullopt;
  if (!version) throw_errors(reading, file, text);
  const auto major = major_version(*version);
  if (!major || *major > 2) {
    reading.check.error("/metaInformation/lifVersion",
                        fmt::format("LIF version '{}' is not supported (1.0.0 and 2.0.0 are)", *version));
    throw_errors(reading, file, text);
  }
  reading.format.v2 = *major == 2;
  list_layouts(reading, document);
  if (!reading.check.has_errors()) choose_layouts(reading);
  if (reading.check.has_errors()) throw_errors(reading, file, text);
  choose_robot_type(reading);
  if (reading.check.has_errors()) throw_errors(reading, file, text);
  lif::read_nodes(reading);
  lif::read_edges(reading);
  lif::read_stations(reading);
  DiagnosticSink kinds_sink;
  const auto rules = options.kinds_file.empty()
                         ? lif::KindRules{}
                         : lif::read_kind_rules(options.kinds_file, kinds_sink, options.limits.csv);
  if (reading.check.has_errors() || !kinds_sink.empty()) {
    std::vector<Diagnostic> kind_problems;
    try {
      kinds_sink.throw_if_any();
    } catch (const InputError& e) {
      kind_problems = e.diagnostics();
    }
    throw_errors(reading, file, text, std::move(kind_problems));
  }
  auto result = build(reading, rules, file, text);
  result.lif_version = *version;
  return result;
}

LifImport import_lif_file(const std::string& path, const LifImportOptions& options) {
  const std::string text = read_text_file(path, options.max_file_bytes);
  return import_lif_text(text, path, options);
}

}  // namespace agvsim
