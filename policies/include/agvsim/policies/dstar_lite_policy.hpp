// `dstar-lite`: each AGV keeps a D* Lite search (Koenig & Likhachev 2002)
// towards its goal. When the safety layer refuses the next node, the AGV
// raises the cost of that arc by the expected price of waiting and repairs its
// plan incrementally: it takes a detour when one is cheaper, else it waits.
// Raised costs fall back once the AGV has moved on.
//
// The layout's D* Lite tables are built once and shared by all AGVs; each AGV
// keeps one search for the whole run and reset()s it for a new goal, so a new
// leg costs what it searches rather than O(nodes + aisles).
//
// A fresh leg's search depends only on its start and goal (reset() makes it
// the search a new DStarLite would be), and until a refusal raises a cost
// the AGV only follows its next hops: the route path() walks. So the route
// of each (start, goal) is kept, and an AGV starting a leg already driven
// follows the kept route without searching; only when something else
// happens (a refusal, a node off the route) is its search brought to where
// the AGV is (reset, search, move_start along the route) and used as before.
// The paper shift drives 2,931 legs, 2,056 of them different; 554 are then
// driven without a search.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/graph/dstar_lite.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

namespace agvsim {

struct DStarLitePolicyConfig {
  // Extra metres a blocked arc costs: a detour up to this much longer than
  // the blocked route is taken instead of waiting (~15 s of waiting at 1 m/s).
  double blocked_penalty_m = 15.0;
  // The same behind a flat or broken AGV: any detour within a few hundred
  // metres beats waiting for a repair (15 min or more) or for good.
  double immobile_penalty_m = 1000.0;
  // Livelock bound: refusals that raise a cost, per leg. Two AGVs that keep
  // detouring around each other never wait, so no deadlock forms and none is
  // resolved; past this many the AGV keeps its way and queues instead.
  std::size_t max_detours_per_leg = 8;
};

class DStarLitePolicy final : public RoutingPolicy {
 public:
  explicit DStarLitePolicy(const Layout& layout, DStarLitePolicyConfig config = {});
  // The searches point into graph_, so the policy stays where it was built.
  DStarLitePolicy(const DStarLitePolicy&) = delete;
  DStarLitePolicy& operator=(const DStarLitePolicy&) = delete;
  std::string_view name() const override { return "dstar-lite"; }
  void start_run(const WorldView& world) override;
  Decision decide(const DecisionContext& ctx) override;

 private:
  struct AgvSearch {
    std::optional<DStarLite> search;  // empty until the AGV's first searched leg
    NodeIndex leg_start = kNoNode;
    NodeIndex leg_goal = kNoNode;
    NodeIndex last_node = kNoNode;
    std::vector<std::pair<NodeIndex, NodeIndex>> raised;  // arcs with a blocked penalty
    std::size_t detours = 0;  // refusals that raised a cost on this leg
    // Following a kept route (search then holds an older leg's state): the
    // AGV stands at (*route)[at], which is last_node. Null: search is the leg's.
    const std::vector<NodeIndex>* route = nullptr;
    std::size_t at = 0;
  };
  void restore_costs(AgvSearch& s);
  void start_leg(AgvSearch& s, NodeIndex start, NodeIndex goal);
  // The search a kept route stands for, at the AGV's place on it.
  void materialise(AgvSearch& s);
  static Decision follow(const AgvSearch& s);

  // Routes of fresh legs by (start << 32 | goal), kept for the policy's
  // life (the graph does not change); at most kMaxKeptRouteNodes nodes in
  // all, after which new routes are searched and not kept.
  static constexpr std::size_t kMaxKeptRouteNodes = std::size_t{1} << 22;  // 16 MiB of nodes
  std::unordered_map<std::uint64_t, std::vector<NodeIndex>> kept_routes_;
  std::size_t kept_route_nodes_ = 0;

  const Layout* layout_;
  DStarLitePolicyConfig config_;
  DStarLiteGraph graph_;  // distance costs; searches_ refer to it
  std::vector<AgvSearch> searches_;
};

}  // namespace agvsim
