#include "agvsim/core/turn_aware_lower_bound.hpp"

#include "pose_search.hpp"
#include "unserved_task.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace agvsim {

using pose_search::add_to_each;
using pose_search::cheapest;
using pose_search::kInfinity;
using pose_search::Pose;
using pose_search::PoseSearch;

double start_heading_rad(const Layout& layout, NodeIndex home) {
  const auto arcs = layout.arcs_from(home);
  return arcs.empty() ? 0.0 : heading_rad_of(layout, home, arcs.front().to);
}

double turn_aware_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                       const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                                       const EnergyModel& energy, ChainEnd end) {
  if (homes.empty()) return 0.0;
  PoseSearch search(layout, motion, energy);
  std::vector<std::vector<std::size_t>> by_agv(homes.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_agv[tasks[t].agv.value_or(t % homes.size()) % homes.size()].push_back(t);
  }
  const double load_j = energy.stationary_j(motion.load_duration_s);
  const double unload_j = energy.stationary_j(motion.unload_duration_s);
  double total_j = 0.0;
  for (std::size_t agv = 0; agv < homes.size(); ++agv) {
    auto& list = by_agv[agv];
    if (list.empty()) continue;
    // The order energy_lower_bound_j assumes.
    std::stable_sort(list.begin(), list.end(),
                     [&](std::size_t a, std::size_t b) { return tasks[a].release_s < tasks[b].release_s; });
    std::vector<Pose> at{{homes[agv], start_heading_rad(layout, homes[agv]), 0.0}};
    for (std::size_t t : list) {
      const Task& task = tasks[t];
      std::vector<Pose> loaded = search.arrivals(at, task.load_nodes, 0.0);
      add_to_each(loaded, load_j);
      at = search.arrivals(loaded, task.unload_nodes, task.payload_kg.value_or(energy.config().default_payload_kg));
      add_to_each(at, unload_j);
      if (at.empty()) refuse_unserved_task(layout, task, agv, homes[agv]);
    }
    const double best = cheapest(end == ChainEnd::home ? search.arrivals(at, {homes[agv]}, 0.0) : at);
    if (!std::isfinite(best)) refuse_no_way_home(layout, agv, homes[agv]);
    total_j += best;
  }
  return total_j;
}

double turn_aware_order_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                             const MotionConfig& motion, const EnergyModel& energy) {
  PoseSearch search(layout, motion, energy);
  const double service_j =
      energy.stationary_j(motion.load_duration_s) + energy.stationary_j(motion.unload_duration_s);
  // A shift repeats its racks and doors: one search per distinct set of load
  // nodes and payload, to every drop-off its orders name at once, stopped
  // when each has its cheapest arrival. A pose's cost does not depend on the
  // targets (they only tell the search when to stop), so each leg gets the
  // value its own search would give.
  using Leg = std::pair<std::vector<NodeIndex>, double>;  // load nodes, payload
  std::map<Leg, std::vector<std::size_t>> by_pickup;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_pickup[{tasks[t].load_nodes, tasks[t].payload_kg.value_or(energy.config().default_payload_kg)}].push_back(t);
  }
  std::vector<double> leg_j(tasks.size(), kInfinity);
  for (const auto& [pickup, orders] : by_pickup) {
    std::map<std::vector<NodeIndex>, std::size_t> drop_index;
    std::vector<std::vector<NodeIndex>> drops;
    for (const std::size_t t : orders) {
      if (drop_index.try_emplace(tasks[t].unload_nodes, drops.size()).second) drops.push_back(tasks[t].unload_nodes);
    }
    std::vector<Pose> starts;
    for (const NodeIndex load : pickup.first) starts.push_back({load, std::nullopt, 0.0});
    const std::vector<double> cheapest_j = search.cheapest_arrivals(starts, drops, pickup.second);
    for (const std::size_t t : orders) leg_j[t] = cheapest_j[drop_index.at(tasks[t].unload_nodes)];
  }
  return sum_order_legs_j(tasks, leg_j, service_j);
}

}  // namespace agvsim
