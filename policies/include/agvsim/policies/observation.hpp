// What a learning AGV sees at a decision (the paper's Section 5.1 state,
// extended as the MADDPG adaptation needs; docs/learning.md lists it):
//   position (x / width, y / height)                                   2
//   heading (cos, sin)                                                 2
//   signed speed of its last move (m/s / max speed)                    1
//   task phase, one-hot (idle, to load, loaded, returning)             4
//   route distance to the goal / distance scale, and the straight-line
//   direction to the goal relative to the heading (cos, sin)           3
//   the next hop of the shortest route (what D* Lite returns on the
//   static layout) as one of the 5 actions, one-hot                    5
//   per relative direction (forward, left, backward, right): an edge
//   leads there (0/1), and the safety layer would grant it now (0/1)   8
//   per action of kAllActions (forward, backward, left, right, halt):
//   1 if it is valid (an edge in its sector; halt always), else 0      5
//   the nearest `nearest_agvs` AGVs: position relative to this one in
//   its own frame / distance scale, and relative heading (cos, sin)    4 each
// 30 + 4 * nearest_agvs numbers (42 with 3 neighbours). The validity mask
// sits at the fixed row kMaskRow, before the neighbours, so its place does
// not depend on nearest_agvs: MaddpgConfig::mask_row points there and the
// learner masks invalid actions' logits with it.
// Everything is relative to the AGV's heading where it can be, so one
// action means the same thing in every place.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <Eigen/Core>

#include <unordered_map>
#include <vector>

namespace agvsim {

struct ObservationConfig {
  std::size_t nearest_agvs = 3;
  double distance_scale_m = 50.0;  // distances are divided by this
};

class ObservationBuilder {
 public:
  // First row of the per-action validity mask (kActionCount rows).
  static constexpr Eigen::Index kMaskRow = 2 + 2 + 1 + 4 + 3 + kActionCount + 8;

  ObservationBuilder(const Layout& layout, ObservationConfig config = {});
  Eigen::Index dim() const;
  // last_speed_mps: the signed speed of the AGV's previous move (0 at start).
  void build(const WorldView& world, std::size_t agv, double last_speed_mps,
             Eigen::Ref<Eigen::VectorXd> out);
  // The action along the shortest route from the AGV's node to its goal
  // (halt at the goal or when there is no route).
  Action route_action(const WorldView& world, std::size_t agv);
  // Route distance from every node to `goal` (cached per goal).
  const std::vector<double>& distances_to(NodeIndex goal);

 private:
  const Layout* layout_;
  ObservationConfig config_;
  RoutePlanner planner_;
  std::unordered_map<NodeIndex, std::vector<double>> to_goal_m_;
};

}  // namespace agvsim
