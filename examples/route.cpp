// Shortest route between two named places of a layout.
//   example_route [LAYOUT [FROM [TO]]]
// Defaults: the paper's warehouse, from "Door" (the nearest door bay: an alias
// names several nodes) to rack slot A24, the unload position of Task 01.
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"

#include <fmt/format.h>

#include <exception>
#include <limits>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  const std::string layout_path = argc > 1 ? argv[1] : AGVSIM_SOURCE_DIR "/data/paper";
  const std::string from_name = argc > 2 ? argv[2] : "Door";
  const std::string to_name = argc > 3 ? argv[3] : "A24";
  try {
    const auto layout = agvsim::load_layout(layout_path);
    const auto from = layout.resolve(from_name);
    const auto to = layout.resolve(to_name);
    if (from.empty() || to.empty()) {
      fmt::print(stderr, "example_route: no node or alias named '{}'\n",
                 from.empty() ? from_name : to_name);
      return 1;
    }
    // With several start candidates, keep the one whose route is shortest.
    agvsim::RoutePlanner planner(layout);
    agvsim::Route best;
    for (const auto start : from) {
      auto route = planner.shortest_route_to_any(start, to);
      if (route.found() && (!best.found() || route.length_m < best.length_m)) best = std::move(route);
    }
    if (!best.found()) {
      fmt::print("no route from {} to {}\n", from_name, to_name);
      return 1;
    }
    std::string ids;
    for (const auto n : best.nodes) ids += (ids.empty() ? "" : " -> ") + layout.node(n).id;
    fmt::print("route {} -> {}: {} nodes, {:.2f} m\n{}\n", from_name, to_name, best.nodes.size(),
               best.length_m, ids);
  } catch (const agvsim::InputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "example_route: {}\n", e.what());
    return 1;
  }
  return 0;
}
