// What a learning AGV sees at a route-level decision: egocentric and
// layout-independent, so one model (parameters shared by the whole fleet)
// drives any fleet size on any layout. docs/learning.md lists every row.
//
//   per action (7 each): valid (the mask), prior logit (-prior_m / T),
//     AGVs on the next nodes of that way / lookahead, an oncoming AGV on a
//     one-lane aisle (0/1), extra metres / distance scale (capped at 1)    35
//   time already waited at this node / max_timed_wait_s                    1
//   route 1's cost to the goal / distance scale (capped at 2)              1
//   task phase one-hot (to load, loaded, returning)                        3
//   other AGVs with the same goal / 5 (capped at 1)                        1
//   payload / the energy model's default payload (capped at 2)             1
//   battery state of charge                                                1
//   per nearest AGV (nearest_agvs): position in this AGV's frame / distance
//     scale, relative heading (cos, sin), moving (0/1)                     5 each
//
// The mask and the prior logits sit at fixed rows (kMaskRow, kPriorRow) so
// replayed observations carry them to the actor's masked softmax.
// discrete_key packs a compact part of the same facts for the Q-table.
#pragma once

#include "agvsim/policies/route_actions.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace agvsim {

struct RouteFeatureConfig {
  std::size_t nearest_agvs = 3;
  double distance_scale_m = 50.0;
  // Prior logits are -prior_m / this: 2 m of detour halves... e^-1 the odds.
  double prior_temperature_m = 2.0;
};

inline constexpr Eigen::Index kMaskRow = 0;
inline constexpr Eigen::Index kPriorRow = kRouteActionCount;

Eigen::Index route_feature_dim(const RouteFeatureConfig& config);

// out must have route_feature_dim rows.
void build_route_features(const RouteFeatureConfig& features, const RouteActionConfig& actions,
                          const RouteChoice& choice, const DecisionContext& ctx, double default_payload_kg,
                          Eigen::Ref<Eigen::VectorXd> out);

// The tabular learner's state: mask, occupancy and oncoming flags of the
// three routes, route 2's detour class, waited-time class, phase, goal queue.
std::uint64_t discrete_key(const RouteChoice& choice, TaskPhase phase);

}  // namespace agvsim
