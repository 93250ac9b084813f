// Prioritised planning (Silver 2005) with SIPP (Phillips & Likhachev 2011).
#include "agvsim/policies/reserve_policy.hpp"

#include <cassert>

namespace agvsim {

ReservePolicy::ReservePolicy(const Layout& layout, ReservePolicyConfig config)
    : layout_(&layout), config_(config), table_(layout), routes_(layout) {}

void ReservePolicy::start_run(const WorldView& world) {
  table_ = ReservationTable(*layout_);
  planner_ = std::make_unique<SafeIntervalPlanner>(*layout_, world.motion(), config_.planner);
  plans_.assign(world.agv_count(), AgvPlan{});
  fleet_registered_ = false;
  last_forget_s_ = world.now_s();
  stats_ = ReserveStats{};
}

void ReservePolicy::register_fleet(const WorldView& world) {
  // The engine places the AGVs after start_run, so this waits for the first
  // decision. Until an AGV plans, it stays where it stands.
  for (std::size_t i = 0; i < world.agv_count(); ++i) {
    const AgvSnapshot a = world.agv(i);
    for (const NodeIndex n : {a.node, a.to_node}) {
      if (n != kNoNode) table_.reserve_standing(i, n, {world.now_s(), kForever_s});
    }
  }
  fleet_registered_ = true;
}

bool ReservePolicy::follows_plan(AgvPlan& p, const DecisionContext& ctx, double now_s) const {
  if (!p.plan || p.goal != ctx.goal || ctx.refused_to != kNoNode) return false;
  const auto& steps = p.plan->steps;
  if (p.at + 1 < steps.size() && steps[p.at + 1].node == ctx.node) ++p.at;
  if (steps[p.at].node != ctx.node || p.at + 1 >= steps.size()) return false;
  const double tolerance_s =
      config_.late_tolerance_s > 0.0 ? config_.late_tolerance_s : config_.planner.safety_margin_s;
  return now_s <= steps[p.at].depart_s + tolerance_s &&
         now_s + tolerance_s >= steps[p.at].arrive_s;
}

void ReservePolicy::make_plan(const DecisionContext& ctx, double now_s) {
  table_.release(ctx.agv);
  AgvPlan& p = plans_[ctx.agv];
  const std::size_t halts = p.goal == ctx.goal ? p.unplanned_halts : 0;
  p = AgvPlan{ctx.goal, std::nullopt, 0, halts};
  const PlanRequest request{ctx.agv, ctx.node, ctx.heading_rad, now_s, ctx.goal};
  auto plan = planner_->plan(request, table_);
  if (!plan) return;
  const bool reserved =
      reserve_plan(table_, *layout_, *plan, ctx.agv, config_.planner.safety_margin_s);
  assert(reserved && "the planner only returns plans that fit the table");
  if (!reserved) {
    table_.release(ctx.agv);
    return;
  }
  p.plan = std::move(plan);
  p.unplanned_halts = 0;
  ++stats_.plans;
}

Decision ReservePolicy::fallback(const DecisionContext& ctx, double now_s) {
  // Keep later plans off the node it stands on and the one it heads for, as
  // long as nobody planned earlier needs them; its next decision releases them.
  const TimeInterval here = table_.standing_interval(ctx.node, now_s, ctx.agv);
  table_.reserve_standing(ctx.agv, ctx.node, here);
  AgvPlan& p = plans_[ctx.agv];
  if (here.end_s == kForever_s && ctx.refused_to == kNoNode &&
      p.unplanned_halts < config_.halts_before_fallback) {
    ++p.unplanned_halts;
    ++stats_.unplanned_halts;
    return Decision::act(Action::halt);
  }
  ++stats_.fallbacks;
  const Route route = routes_.shortest_route(ctx.node, ctx.goal);
  if (route.nodes.size() < 2) return Decision::act(Action::halt);  // unreachable goal
  const NodeIndex next = route.nodes[1];
  const auto gaps = table_.safe_intervals(next, now_s, ctx.agv);
  if (!gaps.empty() && gaps.front().contains(now_s)) table_.reserve_node(ctx.agv, next, gaps.front());
  return Decision::go_to(next);
}

Decision ReservePolicy::decide(const DecisionContext& ctx) {
  assert(planner_ && "start_run comes before the first decision");
  const double now_s = ctx.world->now_s();
  if (!fleet_registered_) register_fleet(*ctx.world);
  if (now_s - last_forget_s_ >= config_.forget_every_s) {
    table_.forget_before(now_s);
    last_forget_s_ = now_s;
  }
  AgvPlan& p = plans_.at(ctx.agv);
  if (!follows_plan(p, ctx, now_s)) {
    if (p.plan && p.goal == ctx.goal) ++stats_.replans;
    make_plan(ctx, now_s);
  }
  if (!p.plan) return fallback(ctx, now_s);
  const PlanStep& step = p.plan->steps[p.at];
  if (now_s < step.depart_s) return Decision::halt_until(step.depart_s);
  return Decision::go_to(p.plan->steps[p.at + 1].node);
}

}  // namespace agvsim
