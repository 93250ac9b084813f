// `shortest`: each AGV follows its A* route on distance with a turn penalty
// (Hart, Nilsson & Raphael 1968, on the line graph so headings count) and
// simply waits when the safety layer refuses a move. The baseline every other
// policy is measured against.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/graph/heading_search.hpp"
#include "agvsim/policies/shortest_route_search.hpp"

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace agvsim {

struct ShortestPolicyConfig {
  // A 90 degree turn at 1 rad/s takes pi/2 s, the time to drive ~1.57 m at 1 m/s.
  double turn_penalty_m_per_rad = 1.0;
};

class ShortestPolicy final : public RoutingPolicy {
 public:
  explicit ShortestPolicy(const Layout& layout, ShortestPolicyConfig config = {});
  std::string_view name() const override { return "shortest"; }
  void start_run(const WorldView& world) override;
  Decision decide(const DecisionContext& ctx) override;

 private:
  struct Plan {
    NodeIndex goal = kNoNode;
    std::vector<NodeIndex> nodes;
    std::size_t at = 0;  // index of the AGV's node in nodes
  };
  const Layout* layout_;
  ShortestPolicyConfig config_;
  // A route with nothing blocked depends only on where the AGV stands, its
  // heading (the bits: an arrival heading repeats exactly) and the goal, and
  // a shift drives the same legs again and again (the paper shift asks 3,195
  // routes, 2,313 different ones), so each is searched once. Kept across
  // runs; at most kMaxCachedRouteNodes nodes in all, after which new routes
  // are searched and not kept.
  struct RouteKey {
    NodeIndex from = kNoNode;
    NodeIndex goal = kNoNode;
    std::uint64_t heading_bits = 0;
    bool operator==(const RouteKey&) const = default;
  };
  struct RouteKeyHash {
    std::size_t operator()(const RouteKey& k) const;
  };
  static constexpr std::size_t kMaxCachedRouteNodes = std::size_t{1} << 22;  // 16 MiB of nodes
  const std::vector<NodeIndex>& route(NodeIndex from, double heading_rad, NodeIndex goal);

  ShortestRouteSearch search_;  // TurnAwarePlanner's routes, turn penalties tabulated
  std::unordered_map<RouteKey, std::vector<NodeIndex>, RouteKeyHash> routes_;
  std::size_t cached_route_nodes_ = 0;
  std::vector<NodeIndex> uncached_route_;  // the last route searched past the cap
  std::vector<Plan> plans_;
};

}  // namespace agvsim
