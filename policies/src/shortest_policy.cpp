#include "agvsim/policies/shortest_policy.hpp"

#include <algorithm>
#include <bit>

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

TurnPenalty turn_penalty(const ShortestPolicyConfig& config) {
  TurnPenalty penalty;
  penalty.per_rad = config.turn_penalty_m_per_rad;
  return penalty;
}

}  // namespace

ShortestPolicy::ShortestPolicy(const Layout& layout, ShortestPolicyConfig config)
    : layout_(&layout), config_(config), search_(layout, turn_penalty(config)) {}

void ShortestPolicy::start_run(const WorldView& world) {
  plans_.assign(world.agv_count(), Plan{});
}

std::size_t ShortestPolicy::RouteKeyHash::operator()(const RouteKey& k) const {
  // splitmix64's finaliser over the three fields: cheap and well spread.
  std::uint64_t h = k.heading_bits ^ (std::uint64_t{k.from} << 32 | k.goal);
  h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ULL;
  h = (h ^ (h >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<std::size_t>(h ^ (h >> 31));
}

const std::vector<NodeIndex>& ShortestPolicy::route(NodeIndex from, double heading_rad, NodeIndex goal) {
  const RouteKey key{from, goal, std::bit_cast<std::uint64_t>(heading_rad)};
  if (const auto kept = routes_.find(key); kept != routes_.end()) return kept->second;
  std::vector<NodeIndex> nodes = search_.route(from, heading_rad, goal);
  if (cached_route_nodes_ + nodes.size() > kMaxCachedRouteNodes) {
    uncached_route_ = std::move(nodes);
    return uncached_route_;
  }
  cached_route_nodes_ += nodes.size();
  return routes_.emplace(key, std::move(nodes)).first->second;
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
    std::vector<NodeIndex> around;
    if (blocked_for_good) around = immobile_nodes(*ctx.world, ctx.agv);
    std::vector<NodeIndex> route = blocked_for_good ? search_.route(ctx.node, ctx.heading_rad, ctx.goal, around)
                                                    : this->route(ctx.node, ctx.heading_rad, ctx.goal);
    // No way around: keep the route and wait behind it (a repair may free it).
    if (route.empty() && blocked_for_good) return Decision::go_to(plan.nodes[plan.at + 1]);
    plan = Plan{ctx.goal, std::move(route), 0};
  }
  if (plan.at + 1 >= plan.nodes.size()) return Decision::act(Action::halt);  // unreachable
  return Decision::go_to(plan.nodes[plan.at + 1]);
}

}  // namespace agvsim
