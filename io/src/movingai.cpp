// MovingAI grid maps and scenarios, the benchmark of Stern et al.,
// "Multi-Agent Pathfinding: Definitions, Variants, and Benchmarks" (SoCS 2019);
// format as documented at https://movingai.com/benchmarks/formats.html.
// A map becomes a 4-connected grid of waypoints 1 m apart; terrain follows the
// benchmark's own reading for ground units: '.', 'G' and 'S' (swamp) passable,
// '@', 'O', 'T' and 'W' (water) blocked.
#include "agvsim/graph/connectivity.hpp"
#include "agvsim/io/csv.hpp"
#include "agvsim/io/csv_table.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/lorr_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/io/text_file.hpp"
#include "id_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

namespace agvsim {
namespace {

constexpr double kCellSize_m = 1.0;
// Scenario fields that are whole numbers: bucket, width, height, start x/y, goal x/y.
constexpr std::size_t kWholeNumberFields[] = {0, 2, 3, 4, 5, 6, 7};

struct TextLine {
  std::size_t number = 0;  // 1-based
  std::string_view text;   // without the line end
};

std::vector<TextLine> split_lines(std::string_view text) {
  std::vector<TextLine> lines;
  std::size_t number = 1;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    std::string_view line = text.substr(0, end);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back({number++, line});
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return lines;
}

std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t')) ++pos;
    const std::size_t start = pos;
    while (pos < text.size() && text[pos] != ' ' && text[pos] != '\t') ++pos;
    if (pos > start) words.push_back(text.substr(start, pos - start));
  }
  return words;
}

// With a tab anywhere the line is tab-separated (a map name may hold spaces);
// otherwise fields are separated by runs of spaces.
std::vector<std::string_view> split_scen_fields(std::string_view text) {
  if (text.find('\t') == std::string_view::npos) return split_words(text);
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = std::min(text.find('\t', start), text.size());
    std::string_view field = text.substr(start, end - start);
    while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
    while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
    fields.push_back(field);
    if (end == text.size()) break;
    start = end + 1;
  }
  return fields;
}

bool blank(std::string_view text) { return split_words(text).empty(); }

// Whose grid it is: the League of Robot Runners writes 'E' (emitter, a
// delivery cell) and 'S' (service point) on its maps, both passable.
enum class GridDialect : bool { movingai, lorr };

std::optional<bool> cell_passable(char c, GridDialect dialect) {
  if (dialect == GridDialect::lorr && c == 'E') return true;
  switch (c) {
    case '.': case 'G': case 'S': return true;
    case '@': case 'O': case 'T': case 'W': return false;
    default: return std::nullopt;
  }
}

std::string char_text(char c) {
  const auto byte = static_cast<unsigned char>(c);
  if (byte >= 0x20 && byte < 0x7f) return fmt::format("'{}'", c);
  return fmt::format("byte 0x{:02x}", byte);
}

std::string cell_id(std::size_t row, std::size_t col) { return fmt::format("r{}c{}", row, col); }

struct MapHeader {
  std::size_t height = 0;
  std::size_t width = 0;
  std::size_t first_row = 0;  // index into the lines
};

std::optional<std::size_t> header_size(const std::string& file, const TextLine& line,
                                       std::string_view word, DiagnosticSink& sink) {
  const auto value = parse_integer(word);
  if (!value || *value < 1) {
    sink.add(file, line.number, fmt::format("'{}' is not a positive whole number", quoted_excerpt(word)));
    return std::nullopt;
  }
  return static_cast<std::size_t>(*value);
}

MapHeader read_map_header(const std::string& file, const std::vector<TextLine>& lines,
                          const LayoutLimits& limits) {
  DiagnosticSink sink;
  MapHeader header;
  bool typed = false, have_height = false, have_width = false;
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const auto words = split_words(lines[i].text);
    if (words.empty()) continue;
    if (words[0] == "map" && words.size() == 1) break;
    if (words.size() != 2) {
      sink.add(file, lines[i].number,
               fmt::format("expected 'type octile', 'height H', 'width W' or 'map', got '{}'",
                           quoted_excerpt(lines[i].text)));
    } else if (words[0] == "type") {
      typed = true;
      if (words[1] != "octile") {
        sink.add(file, lines[i].number, fmt::format("map type '{}' is not 'octile'", quoted_excerpt(words[1])));
      }
    } else if (words[0] == "height" || words[0] == "width") {
      const bool is_height = words[0] == "height";
      bool& seen = is_height ? have_height : have_width;
      if (seen) sink.add(file, lines[i].number, fmt::format("'{}' is given twice", words[0]));
      seen = true;
      const auto size = header_size(file, lines[i], words[1], sink);
      if (size) (is_height ? header.height : header.width) = *size;
    } else {
      sink.add(file, lines[i].number, fmt::format("unknown header line '{}'", quoted_excerpt(lines[i].text)));
    }
  }
  const std::size_t end_line = i < lines.size() ? lines[i].number : 0;
  if (i == lines.size()) sink.add(file, 0, "no 'map' line: not a MovingAI map");
  if (!typed) sink.add(file, end_line, "missing 'type octile' before 'map'");
  if (!have_height) sink.add(file, end_line, "missing 'height' before 'map'");
  if (!have_width) sink.add(file, end_line, "missing 'width' before 'map'");
  sink.throw_if_any();
  // Refused before the grid is allocated; each factor is checked first so the product cannot overflow.
  if (header.height > limits.max_grid_cells || header.width > limits.max_grid_cells ||
      header.height * header.width > limits.max_grid_cells) {
    throw InputError(file, end_line,
                     fmt::format("map of {} x {} cells is larger than the limit of {} cells",
                                 header.height, header.width, limits.max_grid_cells));
  }
  header.first_row = i + 1;
  return header;
}

// The sidecar MAP.kinds.csv (x,y,kind): cells that are park spots, doors,
// chargers... rather than waypoints. x is the column and y the row from the
// top, as in a .scen; the cell must be passable.
std::vector<NodeKind> read_cell_kinds(const std::string& map_file, std::size_t height, std::size_t width,
                                      const std::vector<bool>& passable, const LayoutLimits& limits) {
  std::vector<NodeKind> kinds(height * width, NodeKind::waypoint);
  const std::string path = map_file + ".kinds.csv";
  if (!std::filesystem::exists(path)) return kinds;
  DiagnosticSink sink;
  auto table = read_csv_table(path, CsvSchema{{"x", "y", "kind"}, {}}, sink, limits.csv);
  if (!table || !table->header_ok()) {
    sink.throw_if_any();
    return kinds;
  }
  std::vector<std::size_t> first_line(height * width, 0);
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    const auto x = record.integer("x", Presence::required);
    const auto y = record.integer("y", Presence::required);
    const auto kind_text = record.word("kind", Presence::required);
    const auto kind = kind_text ? parse_node_kind(*kind_text) : std::nullopt;
    if (kind_text && !kind) record.report(fmt::format("unknown node kind '{}'", quoted_excerpt(*kind_text)));
    if (!x || !y || !kind) continue;
    if (*x < 0 || *y < 0 || static_cast<std::size_t>(*x) >= width || static_cast<std::size_t>(*y) >= height) {
      record.report(fmt::format("cell ({}, {}) is outside the {} x {} map", *x, *y, width, height));
      continue;
    }
    const std::size_t cell = static_cast<std::size_t>(*y) * width + static_cast<std::size_t>(*x);
    if (!passable[cell]) {
      record.report(fmt::format("cell ({}, {}) is blocked on the map", *x, *y));
    } else if (first_line[cell] != 0) {
      record.report(fmt::format("cell ({}, {}) is given twice (first on line {})", *x, *y, first_line[cell]));
    } else {
      first_line[cell] = record.line();
      kinds[cell] = *kind;
    }
  }
  sink.throw_if_any();
  return kinds;
}

Layout load_grid_map(const std::string& map_file, const LayoutLimits& limits, LayoutSourceLines* source_lines,
                     GridDialect dialect) {
  const std::string text = read_text_file(map_file, limits.max_map_bytes);
  const auto lines = split_lines(text);
  const MapHeader header = read_map_header(map_file, lines, limits);
  const std::size_t height = header.height, width = header.width;

  DiagnosticSink sink;
  std::vector<bool> passable(height * width, false);
  std::size_t free_cells = 0;
  const std::size_t rows_found = std::min(height, lines.size() - header.first_row);
  for (std::size_t row = 0; row < rows_found; ++row) {
    const TextLine& line = lines[header.first_row + row];
    if (line.text.size() != width) {
      sink.add(map_file, line.number,
               fmt::format("map row {} has {} characters, expected {}", row, line.text.size(),
                           width));
      continue;
    }
    for (std::size_t col = 0; col < width; ++col) {
      const auto open = cell_passable(line.text[col], dialect);
      if (!open) {
        sink.add(map_file, line.number,
                 fmt::format("unknown map character {} in column {}", char_text(line.text[col]),
                             col));
        break;  // one report per row is enough to find it
      }
      passable[row * width + col] = *open;
      if (*open) ++free_cells;
    }
  }
  if (rows_found < height) {
    sink.add(map_file, lines.empty() ? 0 : lines.back().number,
             fmt::format("the map ends after {} of {} rows", rows_found, height));
  }
  for (std::size_t i = header.first_row + rows_found; i < lines.size(); ++i) {
    if (!blank(lines[i].text)) {
      sink.add(map_file, lines[i].number, fmt::format("text after the {} map rows", height));
      break;
    }
  }
  if (free_cells > limits.max_nodes) {
    sink.add(map_file, 0, fmt::format("{} passable cells, more than the limit of {} nodes",
                                      free_cells, limits.max_nodes));
  }
  sink.throw_if_any();
  const std::vector<NodeKind> kinds = read_cell_kinds(map_file, height, width, passable, limits);

  Layout layout;
  LayoutSourceLines source{map_file, map_file, {}, {}};
  auto row_line = [&](std::size_t row) { return lines[header.first_row + row].number; };
  std::vector<NodeIndex> node_at(height * width, kNoNode);
  for (std::size_t row = 0; row < height; ++row) {
    for (std::size_t col = 0; col < width; ++col) {
      if (!passable[row * width + col]) continue;
      const Point position{static_cast<double>(col) * kCellSize_m,
                           static_cast<double>(height - 1 - row) * kCellSize_m};
      node_at[row * width + col] =
          layout.add_node(Node{cell_id(row, col), kinds[row * width + col], position, {}});
      if (source_lines != nullptr) source.node_line.push_back(row_line(row));
    }
  }
  std::size_t aisles = 0;
  // a is the west or north cell of the pair: the aisle is on its row's line.
  auto join = [&](std::size_t a, std::size_t b) {
    if (node_at[a] == kNoNode || node_at[b] == kNoNode) return;
    if (++aisles > limits.max_aisles) {
      throw InputError(map_file, 0, fmt::format("more than the limit of {} aisles",
                                                limits.max_aisles));
    }
    layout.add_aisle(Aisle{node_at[a], node_at[b], kCellSize_m, AisleDirection::both,
                           kNoSpeedLimit, 1});
    if (source_lines != nullptr) source.aisle_line.push_back(row_line(a / width));
  };
  for (std::size_t row = 0; row < height; ++row) {
    for (std::size_t col = 0; col < width; ++col) {
      const std::size_t cell = row * width + col;
      if (col + 1 < width) join(cell, cell + 1);
      if (row + 1 < height) join(cell, cell + width);
    }
  }
  layout.set_outline(Outline{static_cast<double>(width) * kCellSize_m,
                             static_cast<double>(height) * kCellSize_m});
  if (source_lines != nullptr) *source_lines = std::move(source);
  return layout;
}

}  // namespace

Layout load_movingai_map(const std::string& map_file, const LayoutLimits& limits) {
  return load_grid_map(map_file, limits, nullptr, GridDialect::movingai);
}

Layout load_movingai_map(const std::string& map_file, const LayoutLimits& limits,
                         LayoutSourceLines* source_lines) {
  return load_grid_map(map_file, limits, source_lines, GridDialect::movingai);
}

Layout load_lorr_map(const std::string& map_file, const LayoutLimits& limits) {
  return load_grid_map(map_file, limits, nullptr, GridDialect::lorr);
}

std::vector<Task> load_movingai_scen(const std::string& path, const Layout& layout,
                                     std::size_t max_tasks) {
  return load_movingai_scen(path, layout, max_tasks, nullptr);
}

std::vector<Task> load_movingai_scen(const std::string& path, const Layout& layout,
                                     std::size_t max_tasks, std::vector<std::size_t>* task_lines) {
  if (task_lines != nullptr) task_lines->clear();
  const std::string text = read_text_file(path, CsvLimits{}.max_bytes);
  const auto lines = split_lines(text);
  DiagnosticSink sink;
  std::size_t i = 0;
  while (i < lines.size() && blank(lines[i].text)) ++i;
  if (i == lines.size()) throw InputError(path, 0, "empty scenario file");
  const auto version = split_words(lines[i].text);
  if (version.size() != 2 || version[0] != "version" ||
      (version[1] != "1" && version[1] != "1.0")) {
    throw InputError(path, lines[i].number,
                     fmt::format("expected 'version 1', got '{}'", quoted_excerpt(lines[i].text)));
  }
  const Outline outline = layout.outline();
  bool size_reported = false;
  ReachabilityCache reachability(layout);
  std::vector<Task> tasks;
  std::size_t entries = 0;
  for (++i; i < lines.size() && (max_tasks == 0 || entries < max_tasks); ++i) {
    const TextLine& line = lines[i];
    if (blank(line.text)) continue;
    ++entries;
    const auto fields = split_scen_fields(line.text);
    auto report = [&](std::string message) { sink.add(path, line.number, std::move(message)); };
    if (fields.size() != 9) {
      report(fmt::format("expected 9 fields (bucket, map, width, height, start x, start y, goal x, "
                         "goal y, optimal length), found {}", fields.size()));
      continue;
    }
    long long numbers[9] = {};
    bool ok = true;
    for (const std::size_t f : kWholeNumberFields) {
      const auto value = parse_integer(fields[f]);
      if (!value || *value < 0) {
        report(fmt::format("field {} '{}' is not a whole number >= 0", f + 1, quoted_excerpt(fields[f])));
        ok = false;
      } else {
        numbers[f] = *value;
      }
    }
    const auto optimal = parse_double(fields[8]);
    if (!optimal || *optimal < 0.0) {
      report(fmt::format("optimal length '{}' is not a finite number >= 0", quoted_excerpt(fields[8])));
      ok = false;
    }
    if (!ok) continue;
    const auto width = numbers[2], height = numbers[3];
    if (!size_reported && (static_cast<double>(width) != outline.width_m ||
                           static_cast<double>(height) != outline.height_m)) {
      report(fmt::format("scenario is for a {} x {} map but the layout is {} x {}", width, height,
                         outline.width_m, outline.height_m));
      size_reported = true;
    }
    std::optional<NodeIndex> cells[2];
    for (int end = 0; end < 2; ++end) {
      const char* const name = end == 0 ? "start" : "goal";
      const auto x = numbers[4 + 2 * end], y = numbers[5 + 2 * end];
      if (x >= width || y >= height) {
        report(fmt::format("{} ({}, {}) is outside the {} x {} map", name, x, y, width, height));
      } else if (!(cells[end] = layout.find(cell_id(static_cast<std::size_t>(y),
                                                   static_cast<std::size_t>(x))))) {
        report(fmt::format("{} cell ({}, {}) is blocked", name, x, y));
      }
    }
    if (!cells[0] || !cells[1]) continue;
    if (!reachability.reaches(*cells[0], *cells[1])) {
      report(fmt::format("goal {} cannot be reached from start {}", layout.node(*cells[1]).id,
                         layout.node(*cells[0]).id));
      continue;
    }
    Task task;
    task.id = fmt::format("s{}", entries);
    task.type = TaskType::relocated;
    task.load_name = layout.node(*cells[0]).id;
    task.unload_name = layout.node(*cells[1]).id;
    task.load_nodes = {*cells[0]};
    task.unload_nodes = {*cells[1]};
    tasks.push_back(std::move(task));
    if (task_lines != nullptr) task_lines->push_back(line.number);
  }
  sink.throw_if_any();
  return tasks;
}

}  // namespace agvsim
