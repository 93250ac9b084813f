// Reading a layout folder: nodes.csv, edges.csv, optional obstacles.csv and
// layout.csv (docs/formats.md). Every row is checked and every problem is
// reported with its file and line; only a layout without problems is built.
#include "agvsim/io/layout_io.hpp"

#include "agvsim/graph/geometry.hpp"
#include "agvsim/io/csv_table.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/zones_io.hpp"

#include "id_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace agvsim {
namespace {

struct NodeRow {
  Node node;
  std::size_t line = 0;
};

struct AisleRow {
  Aisle aisle;
  std::size_t line = 0;
};

struct ObstacleRow {
  Obstacle obstacle;
  std::size_t line = 0;
};

struct LayoutDraft {
  std::string nodes_file, edges_file, obstacles_file, outline_file;
  std::optional<Outline> outline;
  std::vector<ObstacleRow> obstacles;
  std::vector<NodeRow> nodes;
  std::vector<AisleRow> aisles;
  std::unordered_map<std::string, NodeIndex> node_by_id;  // accepted rows only
  // Every id written in nodes.csv, accepted or not, so an edge to a rejected
  // node is not reported a second time as "unknown node".
  std::unordered_set<std::string> named_ids;
  // False when nodes.csv could not be read or its header is wrong: then no
  // node id is known and edges.csv's endpoints are not checked at all
  // (one note says so) instead of each being reported as unknown.
  bool node_rows_read = false;
};

std::string file_in(const std::string& folder, const char* name) {
  return (std::filesystem::path(folder) / name).string();
}

std::string node_kind_list() {
  std::string text;
  for (int k = 0; k < kNodeKindCount; ++k) {
    if (k > 0) text += k + 1 == kNodeKindCount ? " or " : ", ";
    text += to_string(static_cast<NodeKind>(k));
  }
  return text;
}

std::vector<std::string> split_aliases(std::string_view text, CsvRecord& record) {
  std::vector<std::string> aliases;
  if (text.empty()) return aliases;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    std::string_view alias = text.substr(start, end - start);
    while (!alias.empty() && (alias.front() == ' ' || alias.front() == '\t')) alias.remove_prefix(1);
    while (!alias.empty() && (alias.back() == ' ' || alias.back() == '\t')) alias.remove_suffix(1);
    if (alias.empty()) {
      record.report(fmt::format("empty alias in '{}'", text));
    } else if (!check_no_control_characters(record, "alias", alias)) {
      // reported at the line; the alias is left out
    } else if (std::find(aliases.begin(), aliases.end(), alias) != aliases.end()) {
      record.report(fmt::format("alias '{}' is listed twice", alias));
    } else {
      aliases.emplace_back(alias);
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  return aliases;
}

// A coordinate column, refused beyond kMaxCoordinate_m (1e200 m is a typo,
// and the renderer's and the router's arithmetic must stay finite).
std::optional<double> coordinate(CsvRecord& record, std::string_view column, Presence presence) {
  const auto value = record.real(column, presence);
  if (value && std::abs(*value) > kMaxCoordinate_m) {
    record.report(fmt::format("{} {} is farther than {:g} m from the origin, agvsim's limit for coordinates "
                              "(kMaxCoordinate_m): is it in metres?", column, *value, kMaxCoordinate_m));
    return std::nullopt;
  }
  return value;
}

// A size column: positive, and its far edge (from + size) within the limit too.
std::optional<double> extent(CsvRecord& record, std::string_view column, std::optional<double> from_m) {
  const auto value = record.real(column, Presence::required);
  if (!value) return value;
  if (*value <= 0.0) {
    record.report(fmt::format("{} must be positive, got {}", column, *value));
    return std::nullopt;
  }
  if (from_m && std::abs(*from_m + *value) > kMaxCoordinate_m) {
    record.report(fmt::format("{} {} reaches {} m from the origin, beyond agvsim's limit of {:g} m for "
                              "coordinates (kMaxCoordinate_m): is it in metres?", column, *value,
                              *from_m + *value, kMaxCoordinate_m));
    return std::nullopt;
  }
  return value;
}

void read_outline(LayoutDraft& draft, DiagnosticSink& sink, const CsvLimits& limits) {
  auto table = read_csv_table(draft.outline_file, {{"width_m", "height_m"}, {"min_x_m", "min_y_m"}}, sink,
                              limits);
  if (!table || !table->header_ok()) return;
  if (table->size() == 0) {
    sink.add(draft.outline_file, table->header_line(), "expected one row with width_m,height_m");
    return;
  }
  if (table->size() > 1) {
    sink.add(draft.outline_file, table->line(1), "only one row is allowed (the outline)");
  }
  CsvRecord record(*table, 0, sink);
  // Files from before the origin columns mean a floor from (0, 0).
  const auto min_x = coordinate(record, "min_x_m", Presence::optional).value_or(0.0);
  const auto min_y = coordinate(record, "min_y_m", Presence::optional).value_or(0.0);
  const auto width = extent(record, "width_m", min_x);
  const auto height = extent(record, "height_m", min_y);
  if (record.ok()) draft.outline = Outline{*width, *height, min_x, min_y};
}

void read_obstacles(LayoutDraft& draft, DiagnosticSink& sink, const CsvLimits& limits) {
  auto table = read_csv_table(draft.obstacles_file,
                              {{"id", "kind", "x_m", "y_m", "width_m", "height_m"}, {}}, sink,
                              limits);
  if (!table || !table->header_ok()) return;
  std::unordered_map<std::string, std::size_t> first_line;
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    const auto id = read_id(record, "id", Presence::required);
    const auto kind = record.word("kind", Presence::required);
    const auto x = coordinate(record, "x_m", Presence::required);
    const auto y = coordinate(record, "y_m", Presence::required);
    const auto width = extent(record, "width_m", x);
    const auto height = extent(record, "height_m", y);
    if (id) {
      const auto [it, inserted] = first_line.emplace(std::string(*id), record.line());
      if (!inserted) {
        record.report(fmt::format("duplicate obstacle id '{}' (first on line {})", *id, it->second));
      }
    }
    if (!record.ok()) continue;
    draft.obstacles.push_back(
        {Obstacle{std::string(*id), std::string(*kind), *x, *y, *width, *height}, record.line()});
  }
}

void read_nodes(LayoutDraft& draft, DiagnosticSink& sink, const LayoutLimits& limits) {
  auto table = read_csv_table(draft.nodes_file, {{"id", "kind", "x_m", "y_m"}, {"aliases"}}, sink,
                              limits.csv);
  if (!table || !table->header_ok()) return;
  draft.node_rows_read = true;
  if (table->size() > limits.max_nodes) {
    sink.add(draft.nodes_file, 0,
             fmt::format("{} nodes, more than the limit of {}", table->size(), limits.max_nodes));
    return;
  }
  std::unordered_map<std::string, std::size_t> first_line;
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    const auto id = read_id(record, "id", Presence::required);
    const auto kind_text = record.word("kind", Presence::required);
    const auto x = coordinate(record, "x_m", Presence::required);
    const auto y = coordinate(record, "y_m", Presence::required);
    auto aliases = split_aliases(record.text("aliases"), record);
    std::optional<NodeKind> kind;
    if (kind_text) {
      kind = parse_node_kind(*kind_text);
      if (!kind) {
        record.report(fmt::format("unknown node kind '{}' (expected {})", *kind_text,
                                  node_kind_list()));
      }
    }
    if (id) {
      draft.named_ids.emplace(*id);
      const auto [it, inserted] = first_line.emplace(std::string(*id), record.line());
      if (!inserted) {
        record.report(fmt::format("duplicate node id '{}' (first on line {})", *id, it->second));
      }
    }
    if (!record.ok()) continue;
    draft.node_by_id.emplace(*id, static_cast<NodeIndex>(draft.nodes.size()));
    draft.nodes.push_back({Node{std::string(*id), *kind, Point{*x, *y}, std::move(aliases)},
                           record.line()});
  }
  // An alias may not repeat a node id, wherever in the file that id is defined.
  for (const auto& row : draft.nodes) {
    for (const auto& alias : row.node.aliases) {
      if (const auto it = first_line.find(alias); it != first_line.end()) {
        sink.add(draft.nodes_file, row.line,
                 fmt::format("alias '{}' is also a node id (line {})", alias, it->second));
      }
    }
  }
}

// Looks an edge endpoint up; reports it unless nodes.csv named it in a rejected row.
std::optional<NodeIndex> endpoint(const LayoutDraft& draft, CsvRecord& record, const char* column) {
  const auto id = read_id(record, column, Presence::required);
  if (!id) return std::nullopt;
  if (const auto it = draft.node_by_id.find(std::string(*id)); it != draft.node_by_id.end()) {
    return it->second;
  }
  if (draft.named_ids.contains(std::string(*id))) {
    record.report(fmt::format("{} node '{}' has problems in {}", column, *id, draft.nodes_file));
  } else {
    record.report(fmt::format("{} names an unknown node '{}'", column, *id));
  }
  return std::nullopt;
}

void check_length(const LayoutDraft& draft, CsvRecord& record, Aisle& aisle,
                  double tolerance_m) {
  const Node& from = draft.nodes[aisle.from].node;
  const Node& to = draft.nodes[aisle.to].node;
  const double straight_m = distance_m(from.position, to.position);
  const auto length = record.real("length_m", Presence::optional);
  if (record.empty("length_m")) {
    if (straight_m <= 0.0) {
      record.report(fmt::format("nodes '{}' and '{}' are at the same position: give a positive "
                                "length_m", from.id, to.id));
    }
    aisle.length_m = straight_m;
  } else if (length) {
    if (*length <= 0.0) {
      record.report(fmt::format("length_m must be positive, got {}", *length));
    } else if (*length < straight_m - tolerance_m) {
      record.report(fmt::format("length_m {} is shorter than the straight-line distance {:.3f} "
                                "between '{}' and '{}'", *length, straight_m, from.id, to.id));
    }
    aisle.length_m = *length;
  }
}

void read_edges(LayoutDraft& draft, DiagnosticSink& sink, const LayoutLimits& limits) {
  auto table = read_csv_table(draft.edges_file,
                              {{"from", "to"}, {"length_m", "direction", "max_speed_mps", "lanes"}},
                              sink, limits.csv);
  if (!table || !table->header_ok()) return;
  if (table->size() > limits.max_aisles) {
    sink.add(draft.edges_file, 0,
             fmt::format("{} edges, more than the limit of {}", table->size(), limits.max_aisles));
    return;
  }
  if (!draft.node_rows_read && table->size() > 0) {
    sink.add(draft.edges_file, table->header_line(),
             fmt::format("from and to (and length_m against the distance) were not checked: {} could not be "
                         "read (see above)", draft.nodes_file));
  }
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    Aisle aisle;
    std::optional<NodeIndex> from, to;
    if (draft.node_rows_read) {
      from = endpoint(draft, record, "from");
      to = endpoint(draft, record, "to");
    }
    if (!record.empty("from") && record.text("from") == record.text("to")) {
      record.report(fmt::format("self-loop: from and to are both '{}'", record.text("from")));
    } else if (from && to) {
      aisle.from = *from;
      aisle.to = *to;
      check_length(draft, record, aisle, limits.length_tolerance_m);
    }
    if (const auto text = record.word("direction", Presence::optional)) {
      if (const auto direction = parse_aisle_direction(*text)) {
        aisle.direction = *direction;
      } else {
        record.report(fmt::format("direction '{}' is neither 'both' nor 'forward'", *text));
      }
    }
    if (const auto speed = record.real("max_speed_mps", Presence::optional)) {
      if (*speed <= 0.0) record.report(fmt::format("max_speed_mps must be positive, got {}", *speed));
      aisle.max_speed_mps = *speed;
    }
    if (const auto lanes = record.integer("lanes", Presence::optional)) {
      if (*lanes < 1) {
        record.report(fmt::format("lanes must be at least 1, got {}", *lanes));
      } else if (*lanes > std::numeric_limits<int>::max()) {
        record.report(fmt::format("lanes {} is out of range", *lanes));
      } else {
        aisle.lanes = static_cast<int>(*lanes);
      }
    }
    if (record.ok()) draft.aisles.push_back({aisle, record.line()});
  }
}

std::string point_text(Point p) { return fmt::format("({}, {})", p.x_m, p.y_m); }

// Runs on a layout built from a draft without problems: node i and aisle j
// are draft.nodes[i] and draft.aisles[j].
void check_geometry(const Layout& layout, const LayoutDraft& draft, DiagnosticSink& sink) {
  const Outline outline = layout.outline();
  // Only an explicit outline can leave a node out: the default one holds them all.
  const std::string outline_source =
      draft.outline ? "from " + draft.outline_file : std::string("the bounding box");
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const Node& node = layout.node(n);
    if (!inside_outline(node.position, outline)) {
      sink.add(draft.nodes_file, draft.nodes[n].line,
               fmt::format("node '{}' at {} is outside the outline {} m x {} m from {} to {} ({})", node.id,
                           point_text(node.position), outline.width_m, outline.height_m,
                           point_text({outline.min_x_m, outline.min_y_m}),
                           point_text({outline.max_x_m(), outline.max_y_m()}), outline_source));
    }
    for (const auto& obstacle : layout.obstacles()) {
      if (strictly_inside(node.position, obstacle)) {
        sink.add(draft.nodes_file, draft.nodes[n].line,
                 fmt::format("node '{}' at {} is inside obstacle '{}'", node.id,
                             point_text(node.position), obstacle.id));
      }
    }
  }
  for (AisleIndex a = 0; a < layout.aisle_count(); ++a) {
    const Aisle& aisle = layout.aisle(a);
    const Node& from = layout.node(aisle.from);
    const Node& to = layout.node(aisle.to);
    for (const auto& obstacle : layout.obstacles()) {
      if (segment_crosses_interior(from.position, to.position, obstacle)) {
        sink.add(draft.edges_file, draft.aisles[a].line,
                 fmt::format("aisle '{}'-'{}' passes through obstacle '{}'", from.id, to.id,
                             obstacle.id));
      }
    }
  }
}

}  // namespace

Layout load_layout_folder(const std::string& folder, const LayoutLimits& limits) {
  return load_layout_folder(folder, limits, nullptr);
}

Layout load_layout_folder(const std::string& folder, const LayoutLimits& limits, LayoutSourceLines* lines) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) throw InputError(folder, 0, "not a folder");
  LayoutDraft draft;
  draft.nodes_file = file_in(folder, "nodes.csv");
  draft.edges_file = file_in(folder, "edges.csv");
  draft.obstacles_file = file_in(folder, "obstacles.csv");
  draft.outline_file = file_in(folder, "layout.csv");

  DiagnosticSink sink;
  if (std::filesystem::exists(draft.outline_file, ec)) read_outline(draft, sink, limits.csv);
  if (std::filesystem::exists(draft.obstacles_file, ec)) read_obstacles(draft, sink, limits.csv);
  read_nodes(draft, sink, limits);
  read_edges(draft, sink, limits);
  sink.throw_if_any();

  Layout layout;
  for (auto& row : draft.nodes) layout.add_node(row.node);
  for (const auto& row : draft.aisles) layout.add_aisle(row.aisle);
  for (const auto& row : draft.obstacles) layout.add_obstacle(row.obstacle);
  if (draft.outline) layout.set_outline(*draft.outline);
  check_geometry(layout, draft, sink);
  sink.throw_if_any();
  // A folder with a bad zones.csv is refused like one with a bad edges.csv
  // (load_layout_with_zones returns the zones).
  if (const auto zones = file_in(folder, kZonesFileName); std::filesystem::exists(zones, ec)) {
    read_zones_file(zones, layout, limits.csv);
  }
  if (lines != nullptr) {
    lines->nodes_file = draft.nodes_file;
    lines->edges_file = draft.edges_file;
    lines->node_line.clear();
    lines->aisle_line.clear();
    for (const auto& row : draft.nodes) lines->node_line.push_back(row.line);
    for (const auto& row : draft.aisles) lines->aisle_line.push_back(row.line);
  }
  return layout;
}

}  // namespace agvsim
