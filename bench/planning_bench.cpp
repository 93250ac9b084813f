// Path-planning costs: A* and reverse Dijkstra (RoutePlanner), turn-aware A*,
// and D* Lite's initial plan versus its repair after one blocked arc.
//
// Maps: a paper-sized warehouse grid (82 x 66 m, Section 5.1, 4 m node spacing,
// 21 x 17 = 357 nodes), a MovingAI-like random 100 x 100 grid (20 % obstacles,
// 4-connected) generated in code, and the MovingAI warehouse-10-20-10-2-1 map
// when /work/shared holds it (read with a local parser: the bench must not
// depend on the io library). The D* Lite leg benchmarks also run on the 300-AGV
// shift warehouse (grid_warehouse_for_fleet(300), 5,654 nodes), where a leg's
// set-up used to cost more than its search.
#include "agvsim/graph/dstar_lite.hpp"
#include "agvsim/graph/grid_warehouse.hpp"
#include "agvsim/graph/heading_search.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <benchmark/benchmark.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

constexpr std::uint64_t kSeed = 20240517;
constexpr std::size_t kQueryCount = 256;  // query pairs cycled through
constexpr double kPaperWidth_m = 82.0;
constexpr double kPaperHeight_m = 66.0;
constexpr double kPaperSpacing_m = 4.0;
constexpr double kObstacleShare = 0.2;
constexpr int kRandomMapSide = 100;
constexpr std::size_t kShiftFleet = 300;  // bench/shift_bench's largest case
constexpr const char* kMovingAiMap =
    "/work/shared/benchmarks/movingai/warehouse-10-20-10-2-1.map";

// A 4-connected grid over the free cells of a bitmap, 1 m per cell.
Layout grid_from_cells(const std::vector<std::string>& rows) {
  Layout layout;
  const int height = static_cast<int>(rows.size());
  const int width = height == 0 ? 0 : static_cast<int>(rows.front().size());
  std::vector<NodeIndex> index(static_cast<std::size_t>(width * height), kNoNode);
  const auto free = [&](int x, int y) { return rows[y][x] == '.'; };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (!free(x, y)) continue;
      index[y * width + x] = layout.add_node(Node{std::to_string(x) + "_" + std::to_string(y),
                                                  NodeKind::waypoint, Point{1.0 * x, 1.0 * y}, {}});
    }
  }
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (!free(x, y)) continue;
      if (x + 1 < width && free(x + 1, y)) {
        layout.add_aisle(Aisle{index[y * width + x], index[y * width + x + 1], 1.0});
      }
      if (y + 1 < height && free(x, y + 1)) {
        layout.add_aisle(Aisle{index[y * width + x], index[(y + 1) * width + x], 1.0});
      }
    }
  }
  return layout;
}

Layout paper_grid() {
  const int columns = static_cast<int>(kPaperWidth_m / kPaperSpacing_m) + 1;
  const int rows = static_cast<int>(kPaperHeight_m / kPaperSpacing_m) + 1;
  Layout layout;
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < columns; ++x) {
      layout.add_node(Node{std::to_string(x) + "_" + std::to_string(y), NodeKind::waypoint,
                           Point{kPaperSpacing_m * x, kPaperSpacing_m * y}, {}});
    }
  }
  const auto at = [&](int x, int y) { return static_cast<NodeIndex>(y * columns + x); };
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < columns; ++x) {
      if (x + 1 < columns) layout.add_aisle(Aisle{at(x, y), at(x + 1, y), kPaperSpacing_m});
      if (y + 1 < rows) layout.add_aisle(Aisle{at(x, y), at(x, y + 1), kPaperSpacing_m});
    }
  }
  return layout;
}

Layout random_map() {
  std::mt19937_64 rng(kSeed);
  std::bernoulli_distribution blocked(kObstacleShare);
  std::vector<std::string> rows(kRandomMapSide, std::string(kRandomMapSide, '.'));
  for (auto& row : rows) {
    for (char& cell : row) cell = blocked(rng) ? '@' : '.';
  }
  return grid_from_cells(rows);
}

// MovingAI .map: four header lines, then the rows ('.' and 'G' are passable).
std::optional<Layout> movingai_map() {
  std::ifstream in(kMovingAiMap);
  if (!in) return std::nullopt;
  std::string line;
  for (int header = 0; header < 4 && std::getline(in, line); ++header) {}
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    for (char& cell : line) cell = (cell == '.' || cell == 'G') ? '.' : '@';
    rows.push_back(line);
  }
  return grid_from_cells(rows);
}

// Query pairs that have a route, drawn once from a seeded stream.
std::vector<std::pair<NodeIndex, NodeIndex>> reachable_pairs(const Layout& layout) {
  std::mt19937_64 rng(kSeed + 1);
  std::uniform_int_distribution<NodeIndex> any(0, static_cast<NodeIndex>(layout.node_count() - 1));
  RoutePlanner planner(layout);
  std::vector<std::pair<NodeIndex, NodeIndex>> pairs;
  while (pairs.size() < kQueryCount) {
    const NodeIndex a = any(rng), b = any(rng);
    if (a != b && planner.shortest_route(a, b).found()) pairs.emplace_back(a, b);
  }
  return pairs;
}

const Layout& map_by_index(std::int64_t which) {
  static const Layout paper = paper_grid();
  static const Layout random = random_map();
  static const std::optional<Layout> movingai = movingai_map();
  static const Layout shift = make_grid_warehouse(grid_warehouse_for_fleet(kShiftFleet));
  if (which == 0) return paper;
  if (which == 3) return shift;
  if (which == 1 || !movingai) return random;
  return *movingai;
}

void label(benchmark::State& state, const Layout& layout) {
  static const char* const kNames[] = {"paper-357", "random-100x100", "movingai-warehouse",
                                       "shift-grid-300"};
  const bool fallback = state.range(0) == 2 && !std::filesystem::exists(kMovingAiMap);
  state.SetLabel(std::string(kNames[fallback ? 1 : state.range(0)]) + " (" +
                 std::to_string(layout.node_count()) + " nodes)");
}

void BM_AStarQuery(benchmark::State& state) {
  const Layout& layout = map_by_index(state.range(0));
  const auto pairs = reachable_pairs(layout);
  RoutePlanner planner(layout);
  std::size_t i = 0, expansions = 0;
  for (auto _ : state) {
    const auto [from, to] = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(planner.shortest_route(from, to));
    expansions += planner.last_expansions();
  }
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
  label(state, layout);
}
BENCHMARK(BM_AStarQuery)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_TurnAwareQuery(benchmark::State& state) {
  const Layout& layout = map_by_index(state.range(0));
  const auto pairs = reachable_pairs(layout);
  TurnAwarePlanner planner(layout);
  TurnPenalty penalty;
  penalty.per_turn = 2.0;  // metres-equivalent per turn, a typical weighting
  std::size_t i = 0, expansions = 0;
  for (auto _ : state) {
    const auto [from, to] = pairs[i++ % pairs.size()];
    benchmark::DoNotOptimize(planner.shortest_route_with_turns(from, 0.0, to, penalty));
    expansions += planner.last_expansions();
  }
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
  label(state, layout);
}
BENCHMARK(BM_TurnAwareQuery)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_DistanceField(benchmark::State& state) {
  const Layout& layout = map_by_index(state.range(0));
  RoutePlanner planner(layout);
  const auto pairs = reachable_pairs(layout);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(planner.distances_to(pairs[i++ % pairs.size()].second));
  }
  label(state, layout);
}
BENCHMARK(BM_DistanceField)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_DStarLiteInitialPlan(benchmark::State& state) {
  const Layout& layout = map_by_index(state.range(0));
  const auto pairs = reachable_pairs(layout);
  std::size_t i = 0, expansions = 0;
  for (auto _ : state) {
    const auto [from, to] = pairs[i++ % pairs.size()];
    DStarLite planner(layout, from, to);
    benchmark::DoNotOptimize(planner.cost_to_goal());
    expansions += planner.expansions();
  }
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
  label(state, layout);
}
BENCHMARK(BM_DStarLiteInitialPlan)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);

// A new leg as DStarLitePolicy starts one: the layout's graph built once, one
// search per AGV reset() to the next start and goal. Compare with the fresh
// construction above: the difference is the O(V + E) set-up a leg no longer pays.
void BM_DStarLiteNewLeg(benchmark::State& state) {
  const Layout& layout = map_by_index(state.range(0));
  const auto pairs = reachable_pairs(layout);
  const DStarLiteGraph graph = make_dstar_lite_graph(layout);
  DStarLite planner(graph, pairs.front().first, pairs.front().second);
  std::size_t i = 0, expansions = 0;
  for (auto _ : state) {
    const auto [from, to] = pairs[i++ % pairs.size()];
    planner.reset(from, to);
    benchmark::DoNotOptimize(planner.cost_to_goal());
    expansions += planner.expansions();
  }
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
  label(state, layout);
}
BENCHMARK(BM_DStarLiteNewLeg)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kMicrosecond);

// Block the first arc after the start's next hop, repair, then (untimed) unblock
// and repair again so every iteration starts from the same plan.
void BM_DStarLiteReplanAfterBlock(benchmark::State& state) {
  const Layout& layout = map_by_index(state.range(0));
  const auto pairs = reachable_pairs(layout);
  std::vector<DStarLite> planners;
  std::vector<std::pair<NodeIndex, NodeIndex>> blocked;
  for (const auto& [from, to] : pairs) {
    DStarLite planner(layout, from, to);
    const std::vector<NodeIndex> path = planner.path();
    if (path.size() < 3) continue;
    blocked.emplace_back(path[1], path[2]);
    planners.push_back(std::move(planner));
  }
  std::size_t i = 0, expansions = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % planners.size();
    DStarLite& planner = planners[k];
    const auto [a, b] = blocked[k];
    const double cost = planner.arc_cost(a, b);
    const std::size_t before = planner.expansions();
    planner.set_arc_cost(a, b, kUnreachable);
    benchmark::DoNotOptimize(planner.cost_to_goal());
    expansions += planner.expansions() - before;
    state.PauseTiming();
    planner.set_arc_cost(a, b, cost);
    benchmark::DoNotOptimize(planner.cost_to_goal());
    state.ResumeTiming();
  }
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
  label(state, layout);
}
BENCHMARK(BM_DStarLiteReplanAfterBlock)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The from-scratch alternative to the repair above: A* with the same aisle blocked.
void BM_AStarReplanAfterBlock(benchmark::State& state) {
  const Layout& layout = map_by_index(state.range(0));
  const auto pairs = reachable_pairs(layout);
  RoutePlanner planner(layout);
  std::vector<std::pair<NodeIndex, NodeIndex>> queries;
  std::vector<AisleIndex> avoid;
  for (const auto& [from, to] : pairs) {
    const Route route = planner.shortest_route(from, to);
    if (route.aisles.size() < 2) continue;
    queries.emplace_back(from, to);
    avoid.push_back(route.aisles[1]);
  }
  std::size_t i = 0, expansions = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % queries.size();
    const RouteBlocks blocks{{}, std::span<const AisleIndex>(&avoid[k], 1)};
    benchmark::DoNotOptimize(planner.shortest_route(queries[k].first, queries[k].second, blocks));
    expansions += planner.last_expansions();
  }
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
  label(state, layout);
}
BENCHMARK(BM_AStarReplanAfterBlock)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace agvsim

BENCHMARK_MAIN();
