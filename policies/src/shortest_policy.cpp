#include "agvsim/policies/shortest_policy.hpp"

#include <algorithm>

namespace agvsim {

ShortestPolicy::ShortestPolicy(const Layout& layout, ShortestPolicyConfig config)
    : layout_(&layout), config_(config), planner_(layout) {}

void ShortestPolicy::start_run(const WorldView& world) {
  plans_.assign(world.agv_count(), Plan{});
}

Decision ShortestPolicy::decide(const DecisionContext& ctx) {
  Plan& plan = plans_.at(ctx.agv);
  const bool on_plan = plan.goal == ctx.goal && plan.at < plan.nodes.size() &&
                       plan.nodes[plan.at] == ctx.node;
  const bool advanced = plan.goal == ctx.goal && plan.at + 1 < plan.nodes.size() &&
                        plan.nodes[plan.at + 1] == ctx.node;
  if (advanced) {
    ++plan.at;
  } else if (!on_plan) {
    TurnPenalty penalty;
    penalty.per_rad = config_.turn_penalty_m_per_rad;
    const Route r = planner_.shortest_route_with_turns(ctx.node, ctx.heading_rad, ctx.goal, penalty);
    plan = Plan{ctx.goal, r.nodes, 0};
  }
  if (plan.at + 1 >= plan.nodes.size()) return Decision::act(Action::halt);  // unreachable
  return Decision::go_to(plan.nodes[plan.at + 1]);
}

}  // namespace agvsim
