// `shortest`: each AGV follows its A* route on distance with a turn penalty
// (Hart, Nilsson & Raphael 1968, on the line graph so headings count) and
// simply waits when the safety layer refuses a move. The baseline every other
// policy is measured against.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/graph/heading_search.hpp"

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
  TurnAwarePlanner planner_;
  std::vector<Plan> plans_;
};

}  // namespace agvsim
