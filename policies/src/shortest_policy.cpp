#include "agvsim/policies/shortest_policy.hpp"

#include <algorithm>

namespace agvsim {
namespace {

std::vector<NodeIndex> immobile_nodes(const WorldView& world, std::size_t self) {
  std::vector<NodeIndex> nodes;
  for (std::size_t i = 0; i < world.agv_count(); ++i) {
    const AgvSnapshot a = world.agv(i);
    if (i != self && is_immobile(a.activity)) nodes.push_back(a.node);
  }
  return nodes;
}

}  // namespace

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
  if (advanced) ++plan.at;
  const bool blocked_for_good = (on_plan || advanced) && plan.at + 1 < plan.nodes.size() &&
                                ctx.world && immobile_holder(*ctx.world, plan.nodes[plan.at + 1]);
  if ((!on_plan && !advanced) || blocked_for_good) {
    TurnPenalty penalty;
    penalty.per_rad = config_.turn_penalty_m_per_rad;
    std::vector<NodeIndex> around;
    if (blocked_for_good) around = immobile_nodes(*ctx.world, ctx.agv);
    RouteBlocks blocks;
    blocks.nodes = around;
    Route r = planner_.shortest_route_with_turns(ctx.node, ctx.heading_rad, ctx.goal, penalty, blocks);
    // No way around: keep the route and wait behind it (a repair may free it).
    if (!r.found() && blocked_for_good) return Decision::go_to(plan.nodes[plan.at + 1]);
    plan = Plan{ctx.goal, std::move(r.nodes), 0};
  }
  if (plan.at + 1 >= plan.nodes.size()) return Decision::act(Action::halt);  // unreachable
  return Decision::go_to(plan.nodes[plan.at + 1]);
}

}  // namespace agvsim
