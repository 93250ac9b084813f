#include "agvsim/policies/dstar_lite_policy.hpp"

namespace agvsim {
namespace {

std::uint64_t leg_key(NodeIndex start, NodeIndex goal) { return std::uint64_t{start} << 32 | goal; }

}  // namespace

DStarLitePolicy::DStarLitePolicy(const Layout& layout, DStarLitePolicyConfig config)
    : layout_(&layout), config_(config), graph_(make_dstar_lite_graph(layout)) {}

void DStarLitePolicy::start_run(const WorldView& world) {
  searches_.clear();
  searches_.resize(world.agv_count());
}

void DStarLitePolicy::restore_costs(AgvSearch& s) {
  for (const auto& [from, to] : s.raised) {
    s.search->set_arc_cost(from, to, layout_->arc_between(from, to)->length_m);
  }
  s.raised.clear();
}

// A new leg's search: what a fresh DStarLite(graph_, start, goal) is.
void DStarLitePolicy::start_leg(AgvSearch& s, NodeIndex start, NodeIndex goal) {
  // reset() also drops the raised costs: the new leg starts from distances.
  if (!s.search) s.search.emplace(graph_, start, goal);
  else s.search->reset(start, goal);
  s.raised.clear();
  s.detours = 0;
}

void DStarLitePolicy::materialise(AgvSearch& s) {
  // The calls the AGV's search would have had, minus those that change
  // nothing (a next_hop after a move along the route repairs nothing).
  start_leg(s, s.leg_start, s.leg_goal);
  s.search->next_hop();
  for (std::size_t i = 1; i <= s.at; ++i) s.search->move_start((*s.route)[i]);
  s.route = nullptr;
}

Decision DStarLitePolicy::follow(const AgvSearch& s) {
  if (s.at + 1 >= s.route->size()) return Decision::act(Action::halt);  // at the goal, as next_hop
  return Decision::go_to((*s.route)[s.at + 1]);
}

Decision DStarLitePolicy::decide(const DecisionContext& ctx) {
  AgvSearch& s = searches_.at(ctx.agv);
  const bool new_leg = (!s.search && !s.route) || s.leg_goal != ctx.goal;
  if (s.route && !new_leg) {
    if (ctx.refused_to == kNoNode && ctx.node == s.last_node) return follow(s);
    if (ctx.refused_to == kNoNode && s.at + 1 < s.route->size() && ctx.node == (*s.route)[s.at + 1]) {
      ++s.at;
      s.last_node = ctx.node;
      return follow(s);
    }
    materialise(s);
  }
  if (new_leg) {
    s.route = nullptr;
    s.leg_start = ctx.node;
    s.leg_goal = ctx.goal;
    s.last_node = ctx.node;
    if (ctx.refused_to == kNoNode) {
      if (const auto kept = kept_routes_.find(leg_key(ctx.node, ctx.goal)); kept != kept_routes_.end()) {
        s.route = &kept->second;
        s.at = 0;
        s.raised.clear();
        s.detours = 0;
        return follow(s);
      }
    }
    start_leg(s, ctx.node, ctx.goal);
    if (ctx.refused_to == kNoNode) {
      const NodeIndex next = s.search->next_hop();
      std::vector<NodeIndex> route = s.search->path();  // the next hops from here on, searched already
      if (!route.empty() && kept_route_nodes_ + route.size() <= kMaxKeptRouteNodes) {
        kept_route_nodes_ += route.size();
        kept_routes_.emplace(leg_key(ctx.node, ctx.goal), std::move(route));
      }
      if (next == kNoNode) return Decision::act(Action::halt);
      return Decision::go_to(next);
    }
  } else if (ctx.node != s.last_node) {
    restore_costs(s);
    s.search->move_start(ctx.node);
  }
  s.last_node = ctx.node;
  if (ctx.refused_to != kNoNode) {
    // Behind a flat or broken AGV the wait has no end in sight: only a detour
    // of any length, if one exists, is worth taking, and the raised cost
    // stays for the rest of the leg (it does not fall back as the AGV moves).
    const bool for_good = ctx.world && immobile_holder(*ctx.world, ctx.refused_to);
    const double base = s.search->arc_cost(ctx.node, ctx.refused_to);
    if (for_good) {
      s.search->set_arc_cost(ctx.node, ctx.refused_to, base + config_.immobile_penalty_m);
    } else if (s.detours < config_.max_detours_per_leg) {
      // Livelock bound: after this many detours on one leg it keeps its way
      // and queues, so a standoff becomes a wait the deadlock resolver sees.
      ++s.detours;
      s.search->set_arc_cost(ctx.node, ctx.refused_to, base + config_.blocked_penalty_m);
      s.raised.emplace_back(ctx.node, ctx.refused_to);
    }
  }
  const NodeIndex next = s.search->next_hop();
  if (next == kNoNode) return Decision::act(Action::halt);
  return Decision::go_to(next);
}

}  // namespace agvsim
