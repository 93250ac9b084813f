#include "agvsim/policies/dstar_lite_policy.hpp"

namespace agvsim {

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

Decision DStarLitePolicy::decide(const DecisionContext& ctx) {
  AgvSearch& s = searches_.at(ctx.agv);
  if (!s.search) {
    s.search.emplace(graph_, ctx.node, ctx.goal);
    s.raised.clear();
    s.detours = 0;
  } else if (s.search->goal() != ctx.goal) {
    // reset() also drops the raised costs: the new leg starts from distances.
    s.search->reset(ctx.node, ctx.goal);
    s.raised.clear();
    s.detours = 0;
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
