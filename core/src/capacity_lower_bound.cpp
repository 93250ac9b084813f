// The capacity-aware energy bound (capacity_lower_bound.hpp): the slot
// argument of one-machine scheduling with release dates and equal service
// times (the k-th job on a machine starts >= the first release + (k - 1)
// services), per node of a shared service set, with AGVs matched to slots
// by a min-cost assignment.
#include "agvsim/core/capacity_lower_bound.hpp"

#include "pose_search.hpp"

#include "agvsim/core/assignment.hpp"
#include "agvsim/core/turn_aware_lower_bound.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using pose_search::add_to_each;
using pose_search::cheapest;
using pose_search::kInfinity;
using pose_search::Pose;
using pose_search::PoseSearch;
using Weights = PoseSearch::Weights;

constexpr std::size_t kNoStage = static_cast<std::size_t>(-1);

// One service of an AGV's chain: the leg to one of `nodes` with the payload
// it carries, then `service_s` standing there. A task's load stage carries
// its release: the AGV is given the task no earlier.
struct Stage {
  std::vector<NodeIndex> nodes;
  double payload_kg = 0.0;
  double service_s = 0.0;
  std::optional<double> release_s;
};

// The chain the tight bound assumes: tasks in release order, then home
// (with ChainEnd::home). Its first 2 x tasks stages are the services.
std::vector<Stage> chain_of(const std::vector<Task>& tasks, std::vector<std::size_t> list, NodeIndex home,
                            const MotionConfig& motion, const EnergyModel& energy, ChainEnd end) {
  std::stable_sort(list.begin(), list.end(),
                   [&](std::size_t a, std::size_t b) { return tasks[a].release_s < tasks[b].release_s; });
  std::vector<Stage> stages;
  for (const std::size_t t : list) {
    const Task& task = tasks[t];
    stages.push_back({task.load_nodes, 0.0, motion.load_duration_s, task.release_s});
    stages.push_back({task.unload_nodes, task.payload_kg.value_or(energy.config().default_payload_kg),
                      motion.unload_duration_s, std::nullopt});
  }
  if (end == ChainEnd::home) stages.push_back({{home}, 0.0, 0.0, std::nullopt});
  return stages;
}

std::vector<NodeIndex> sorted(std::vector<NodeIndex> nodes) {
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  return nodes;
}

class ChainSearch {
 public:
  ChainSearch(PoseSearch& search, const EnergyModel& energy) : search_(&search), energy_(&energy) {}

  // The poses after stages [first, last), each with its service, from
  // `poses`; stage `pinned` goes to `pinned_node` alone. With `timed` the
  // costs are seconds and a release holds the AGV until it.
  std::vector<Pose> run(std::vector<Pose> poses, const std::vector<Stage>& stages, std::size_t first,
                        std::size_t last, Weights weights, bool timed, std::size_t pinned = kNoStage,
                        NodeIndex pinned_node = kNoNode) {
    for (std::size_t k = first; k < last && !poses.empty(); ++k) {
      const Stage& stage = stages[k];
      if (timed && stage.release_s) hold_until(poses, *stage.release_s);
      const std::vector<NodeIndex> only{pinned_node};
      poses = search_->arrivals(poses, k == pinned ? only : stage.nodes, stage.payload_kg, weights);
      add_to_each(poses, weights.per_j * energy_->stationary_j(stage.service_s) + weights.per_s * stage.service_s);
    }
    return poses;
  }

  // Every pose stage k's service at `node` can start from (each heading it
  // can arrive with), at the time it arrives there after stages [0, k).
  std::vector<Pose> arrivals_at(const std::vector<Pose>& start, const std::vector<Stage>& stages, std::size_t k,
                                NodeIndex node) {
    std::vector<Pose> poses = run(start, stages, 0, k, kTime, true);
    if (stages[k].release_s) hold_until(poses, *stages[k].release_s);
    return search_->arrivals(poses, {node}, stages[k].payload_kg, kTime);
  }

  static constexpr Weights kTime{0.0, 1.0};

 private:
  static void hold_until(std::vector<Pose>& poses, double release_s) {
    for (Pose& p : poses) p.cost_j = std::max(p.cost_j, release_s);
  }

  PoseSearch* search_;
  const EnergyModel* energy_;
};

// Whether every maneuver costs at least the stationary power over its
// seconds, so that the walk's weights are >= 0 and E_i splits as above.
bool moving_never_draws_less_than_standing(const MotionConfig& motion, const EnergyModel& energy) {
  if (motion.acceleration_mps2 > 0.0) return false;
  const EnergyConfig& c = energy.config();
  return c.preset != EnergyPreset::paper || c.moving_power_w >= energy.stationary_power_w();
}

}  // namespace

double capacity_energy_lower_bound_j(const Layout& layout, const std::vector<Task>& tasks,
                                     const std::vector<NodeIndex>& homes, const MotionConfig& motion,
                                     const EnergyModel& energy, const CapacityBoundConfig& config,
                                     std::optional<double> known_tight_j, ChainEnd end) {
  const double tight_j =
      known_tight_j ? *known_tight_j : turn_aware_energy_lower_bound_j(layout, tasks, homes, motion, energy, end);
  if (homes.empty() || !moving_never_draws_less_than_standing(motion, energy)) return tight_j;
  std::vector<std::vector<std::size_t>> by_agv(homes.size());
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    by_agv[tasks[t].agv.value_or(t % homes.size()) % homes.size()].push_back(t);
  }
  std::vector<std::vector<Stage>> chains(homes.size());
  std::map<std::vector<NodeIndex>, std::set<std::size_t>> agvs_serving;  // by node set
  for (std::size_t agv = 0; agv < homes.size(); ++agv) {
    if (by_agv[agv].empty()) continue;
    chains[agv] = chain_of(tasks, by_agv[agv], homes[agv], motion, energy, end);
    for (std::size_t k = 0; k < 2 * by_agv[agv].size(); ++k) agvs_serving[sorted(chains[agv][k].nodes)].insert(agv);
  }
  // Each AGV's first service at a set another AGV serves too; the AGVs
  // whose first such set is the same form a group.
  std::map<std::vector<NodeIndex>, std::vector<std::pair<std::size_t, std::size_t>>> groups;  // (agv, stage)
  for (std::size_t agv = 0; agv < homes.size(); ++agv) {
    for (std::size_t k = 0; k < 2 * by_agv[agv].size(); ++k) {
      auto key = sorted(chains[agv][k].nodes);
      if (agvs_serving[key].size() < 2) continue;
      groups[std::move(key)].emplace_back(agv, k);
      break;
    }
  }

  PoseSearch search(layout, motion, energy);
  ChainSearch chain(search, energy);
  const double rest_w = energy.stationary_power_w();
  const Weights beyond_standing{1.0, -rest_w};
  double gain_j = 0.0;
  for (const auto& [nodes, members] : groups) {
    const std::size_t n = members.size();
    if (n < 2 || n * nodes.size() * n > config.max_slot_entries) continue;
    double shortest_service_s = kInfinity;
    for (const auto& [agv, k] : members) shortest_service_s = std::min(shortest_service_s, chains[agv][k].service_s);
    if (!(shortest_service_s > 0.0)) continue;  // services take no time: no queue to count
    double tight_terms_j = 0.0;
    std::vector<std::vector<double>> walk_j(n), arrive_s(n), rest_s(n);
    for (std::size_t m = 0; m < n; ++m) {
      const auto [agv, k] = members[m];
      const std::vector<Stage>& stages = chains[agv];
      const std::vector<Pose> start{{homes[agv], start_heading_rad(layout, homes[agv]), 0.0}};
      tight_terms_j += cheapest(chain.run(start, stages, 0, stages.size(), Weights{}, false));
      for (const NodeIndex d : nodes) {
        walk_j[m].push_back(cheapest(chain.run(start, stages, 0, stages.size(), beyond_standing, false, k, d)));
        std::vector<Pose> at_d = chain.arrivals_at(start, stages, k, d);
        arrive_s[m].push_back(cheapest(at_d));
        for (Pose& p : at_d) p.cost_j = 0.0;  // the rest of the chain, timed from the service's start
        rest_s[m].push_back(cheapest(chain.run(std::move(at_d), stages, k + 1, stages.size(),
                                               ChainSearch::kTime, false)));
      }
    }
    std::vector<std::vector<double>> slot_j(n, std::vector<double>(nodes.size() * n, kInfinity));
    for (std::size_t j = 0; j < nodes.size(); ++j) {
      double first_s = kInfinity;
      for (std::size_t m = 0; m < n; ++m) first_s = std::min(first_s, arrive_s[m][j]);
      for (std::size_t m = 0; m < n; ++m) {
        const double service_s = chains[members[m].first][members[m].second].service_s;
        if (!std::isfinite(walk_j[m][j] + arrive_s[m][j] + rest_s[m][j])) continue;
        for (std::size_t position = 0; position < n; ++position) {
          const double start_s = std::max(arrive_s[m][j], first_s + static_cast<double>(position) * shortest_service_s);
          slot_j[m][j * n + position] = walk_j[m][j] + rest_w * (start_s + service_s + rest_s[m][j]);
        }
      }
    }
    const auto pairs = min_cost_assignment(slot_j);
    if (pairs.size() != n) continue;  // cannot happen: each AGV reaches some node of its set
    double match_j = 0.0, largest_j = 0.0;
    for (const auto& [m, slot] : pairs) {
      match_j += slot_j[m][slot];
      largest_j = std::max(largest_j, slot_j[m][slot]);
    }
    // min_cost_assignment is optimal for its costs rounded to far below
    // 2^-20 of the largest (assignment.cpp): take off that much per pair, so
    // that the rounding can never lift the bound over the true optimum.
    match_j -= static_cast<double>(n) * std::ldexp(largest_j, -20);
    gain_j += std::max(0.0, match_j - tight_terms_j);
  }
  return tight_j + gain_j;
}

}  // namespace agvsim
