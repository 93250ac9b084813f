// Layout folders (nodes.csv, edges.csv, optional obstacles.csv and layout.csv)
// and MovingAI grid maps. See docs/formats.md for the columns.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/io/csv.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace agvsim {

struct LayoutLimits {
  std::size_t max_nodes = 2'000'000;
  std::size_t max_aisles = 8'000'000;
  // MovingAI maps: height x width is refused above this before anything is allocated.
  std::size_t max_grid_cells = 2'000'000;
  std::size_t max_map_bytes = std::size_t{64} << 20;
  // A written length_m may fall short of the straight line by this much (rounding).
  double length_tolerance_m = 1e-3;
  CsvLimits csv;
};

// Where each node and aisle of a loaded layout was written, so checks that run
// on the built layout (`agvsim layout validate`'s traps) can say file:line.
// A layout folder: nodes.csv's and edges.csv's row lines. A MovingAI map: both
// files are the .map; a cell's node is on its grid row's line, an aisle on the
// line of its west or north cell.
struct LayoutSourceLines {
  std::string nodes_file, edges_file;
  std::vector<std::size_t> node_line;   // [NodeIndex], 1-based
  std::vector<std::size_t> aisle_line;  // [AisleIndex], 1-based
};

// Reads a layout folder and validates it; throws InputError with every problem found.
Layout load_layout_folder(const std::string& folder, const LayoutLimits& limits = {});
// Reads a MovingAI octile .map as a 4-connected grid of waypoints 1 m apart.
Layout load_movingai_map(const std::string& map_file, const LayoutLimits& limits = {});
// A folder or a .map file, decided by the path.
Layout load_layout(const std::string& path, const LayoutLimits& limits = {});
// The same, also filling `lines` (when not null) for the layout returned.
Layout load_layout_folder(const std::string& folder, const LayoutLimits& limits, LayoutSourceLines* lines);
Layout load_movingai_map(const std::string& map_file, const LayoutLimits& limits, LayoutSourceLines* lines);
Layout load_layout(const std::string& path, const LayoutLimits& limits, LayoutSourceLines* lines);

// Writes a layout folder (used by the paper-layout generator and round-trip tests).
void write_layout_folder(const Layout& layout, const std::string& folder);

}  // namespace agvsim
