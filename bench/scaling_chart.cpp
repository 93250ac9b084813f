// bench/scaling.svg from bench/scaling.csv (written by `bash bench/run_anchors.sh
// --scaling`): wall time and peak memory of an 8-hour shift against the fleet
// size, log-log, with the project's own chart code (reports/chart.hpp).
// The charts have linear axes only, so the values are plotted as log10 and a
// slope-1 line through the smallest fleet's wall time shows what linear
// growth would be: wherever the wall-time line is steeper, cost grows faster
// than the fleet.
//
//   scaling_chart bench/scaling.csv bench/scaling.svg
#include "agvsim/reports/chart.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr double kMostOrdersDone = 0.9;  // below this share a shift counts as gridlocked

// The CSV's header names -> column; rows as numbers (every column is numeric).
struct ScalingTable {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& name) const { return rows.at(row).at(column.at(name)); }
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  return cells;
}

ScalingTable read_scaling_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  ScalingTable table;
  std::string line;
  std::getline(in, line);
  const auto header = split_csv_line(line);
  for (std::size_t i = 0; i < header.size(); ++i) table.column[header[i]] = i;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    for (const std::string& cell : split_csv_line(line)) row.push_back(std::stod(cell));
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc != 3) {
    std::fprintf(stderr, "usage: scaling_chart SCALING_CSV OUT_SVG\n");
    return 2;
  }
  const ScalingTable table = read_scaling_csv(argv[1]);
  if (table.rows.empty()) throw std::runtime_error("no rows in " + std::string(argv[1]));

  agvsim::LineSeries wall{.label = "wall time (s)"};
  // CPU time beside wall time: on a shared machine wall time also counts the waits for a core.
  agvsim::LineSeries cpu{.label = "CPU time (s)"};
  agvsim::LineSeries memory{.label = "peak memory (MB)"};
  agvsim::LineSeries events{.label = "events (millions)"};
  agvsim::LineSeries linear{.label = "linear from 10 AGVs (slope 1)", .colour = "#999999", .width_px = 1.0};
  const double n0 = table.at(0, "agvs");
  const double wall0 = table.at(0, "wall_s");
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const double x = std::log10(table.at(r, "agvs"));
    wall.points.push_back({x, std::log10(table.at(r, "wall_s"))});
    cpu.points.push_back({x, std::log10(table.at(r, "cpu_s"))});
    memory.points.push_back({x, std::log10(table.at(r, "peak_rss_mb"))});
    events.points.push_back({x, std::log10(table.at(r, "events") / 1e6)});
    linear.points.push_back({x, std::log10(wall0 * table.at(r, "agvs") / n0)});
  }
  // A fleet that gridlocked did less work, so its point is not on the same curve: say so.
  std::string stalled;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const double done = table.at(r, "orders_done") / table.at(r, "orders");
    if (done < kMostOrdersDone) {
      stalled += (stalled.empty() ? "; gridlocked, AGVs (orders done): " : ", ") +
                 std::to_string(static_cast<int>(table.at(r, "agvs"))) + " (" +
                 std::to_string(static_cast<int>(100.0 * done)) + " %)";
    }
  }
  agvsim::LineChart chart{
      .title = "An 8-hour shift on grid_warehouse_for_fleet(n): cost against fleet size",
      .subtitle = "dstar-lite, fifo-nearest, 35 orders per AGV; axes log10" + stalled,
      .x = {.name = "AGVs", .unit = "log10"},
      .y = {.name = "value", .unit = "log10"},
      .series = {wall, cpu, memory, events, linear}};
  std::ofstream out(argv[2]);
  out << agvsim::render_line_chart(chart);
  if (!out) throw std::runtime_error("cannot write " + std::string(argv[2]));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "scaling_chart: %s\n", e.what());
  return 1;
}
