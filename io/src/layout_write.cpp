// Writing a layout folder that load_layout_folder reads back unchanged, and
// choosing the reader for a path.
#include "agvsim/io/csv.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/lif_io.hpp"
#include "agvsim/io/opentcs_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace agvsim {
namespace {

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path.string(), 0, "cannot open the file for writing");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw InputError(path.string(), 0, "write error");
}

std::string joined_aliases(const Node& node) {
  std::string text;
  for (const auto& alias : node.aliases) {
    if (alias.find(';') != std::string::npos) {
      throw std::invalid_argument(
          fmt::format("alias '{}' of node '{}' contains ';', the alias separator", alias, node.id));
    }
    if (!text.empty()) text += ';';
    text += alias;
  }
  return text;
}

std::string nodes_csv(const Layout& layout) {
  std::string text = "id,kind,x_m,y_m,aliases\n";
  for (const auto& node : layout.nodes()) {
    fmt::format_to(std::back_inserter(text), "{},{},{},{},{}\n", csv_quoted(node.id),
                   to_string(node.kind), node.position.x_m, node.position.y_m,
                   csv_quoted(joined_aliases(node)));
  }
  return text;
}

std::string edges_csv(const Layout& layout) {
  std::string text = "from,to,length_m,direction,max_speed_mps,lanes\n";
  for (const auto& aisle : layout.aisles()) {
    const std::string speed =
        std::isfinite(aisle.max_speed_mps) ? fmt::format("{}", aisle.max_speed_mps) : "";
    fmt::format_to(std::back_inserter(text), "{},{},{},{},{},{}\n",
                   csv_quoted(layout.node(aisle.from).id), csv_quoted(layout.node(aisle.to).id),
                   aisle.length_m, to_string(aisle.direction), speed, aisle.lanes);
  }
  return text;
}

std::string obstacles_csv(const Layout& layout) {
  std::string text = "id,kind,x_m,y_m,width_m,height_m\n";
  for (const auto& o : layout.obstacles()) {
    fmt::format_to(std::back_inserter(text), "{},{},{},{},{},{}\n", csv_quoted(o.id),
                   csv_quoted(o.kind), o.x_m, o.y_m, o.width_m, o.height_m);
  }
  return text;
}

}  // namespace

void write_layout_folder(const Layout& layout, const std::string& folder) {
  const std::filesystem::path dir(folder);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(folder, 0, fmt::format("cannot create the folder: {}", ec.message()));
  write_file(dir / "nodes.csv", nodes_csv(layout));
  write_file(dir / "edges.csv", edges_csv(layout));
  write_file(dir / "obstacles.csv", obstacles_csv(layout));
  // Without an explicit outline the reader derives the same bounding box, so
  // layout.csv is written only when there is one (a stale one is removed).
  const auto outline_path = dir / "layout.csv";
  if (layout.has_explicit_outline()) {
    const Outline outline = layout.outline();
    // The origin columns only when the floor does not start at (0, 0): so
    // files from before them are written byte for byte as they were.
    const bool at_origin = outline.min_x_m == 0.0 && outline.min_y_m == 0.0;
    write_file(outline_path,
               at_origin ? fmt::format("width_m,height_m\n{},{}\n", outline.width_m, outline.height_m)
                         : fmt::format("width_m,height_m,min_x_m,min_y_m\n{},{},{},{}\n", outline.width_m,
                                       outline.height_m, outline.min_x_m, outline.min_y_m));
  } else {
    std::filesystem::remove(outline_path, ec);
    if (ec) throw InputError(outline_path.string(), 0, "cannot remove the old outline file");
  }
}

Layout load_layout(const std::string& path, const LayoutLimits& limits) {
  return load_layout(path, limits, nullptr);
}

Layout load_layout(const std::string& path, const LayoutLimits& limits, LayoutSourceLines* lines) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return load_layout_folder(path, limits, lines);
  if (std::filesystem::path(path).extension() == ".map") return load_movingai_map(path, limits, lines);
  if (is_lif_path(path)) {  // VDA LIF: its only layout and robot type (agvsim layout import chooses)
    LifImportOptions options;
    options.limits = limits;
    auto imported = import_lif_file(path, options);
    if (lines != nullptr) *lines = std::move(imported.lines);
    return std::move(imported.layout);
  }
  if (is_opentcs_path(path)) {  // openTCS plant model: kinds from its locations (agvsim layout import --kinds)
    OpenTcsImportOptions options;
    options.limits = limits;
    auto imported = import_opentcs_file(path, options);
    if (lines != nullptr) *lines = std::move(imported.lines);
    return std::move(imported.layout);
  }
  const bool exists = std::filesystem::exists(path, ec);
  throw InputError(path, 0,
                   exists ? "not a layout folder or .map file"
                          : "not a layout folder or .map file (no such file or folder)");
}

}  // namespace agvsim
