// `eco`: energy-costed prioritised SIPP (Silver 2005; Phillips & Likhachev
// 2011) improved by MAPF-LNS (Li et al., IJCAI 2021). This file: following a
// plan, repairing it, and driving without one. eco_fleet_plan.cpp plans.
#include "agvsim/policies/eco_policy.hpp"

#include "reservation_steps.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {

EcoPolicy::EcoPolicy(const Layout& layout, EcoPolicyConfig config)
    : layout_(&layout), config_(config), table_(layout), routes_(layout), lns_random_(config.seed) {}

void EcoPolicy::start_run(const WorldView& world) {
  table_ = ReservationTable(*layout_);
  SafeIntervalConfig planner_config = config_.planner;
  planner_config.moving_weight = 0.0;  // the energy objective of each request decides
  planner_ = std::make_unique<SafeIntervalPlanner>(*layout_, world.motion(), planner_config);
  energy_ = world.energy();
  plans_.assign(world.agv_count(), AgvPlan{});
  homes_.assign(world.agv_count(), kNoNode);
  payloads_kg_.assign(world.agv_count(), world.energy().config().default_payload_kg);
  exit_nodes_.assign(layout_->node_count(), std::nullopt);
  // A fresh stream per run, so that a run depends on its seed alone.
  lns_random_.seed(config_.seed);
  fleet_registered_ = false;
  last_forget_s_ = world.now_s();
  stats_ = EcoStats{};
}

const TimedPlan* EcoPolicy::current_plan(std::size_t agv) const {
  if (agv >= plans_.size() || !plans_[agv].plan) return nullptr;
  return &*plans_[agv].plan;
}

void EcoPolicy::register_fleet(const WorldView& world) {
  // The engine places the AGVs after start_run; until an AGV plans it stays
  // where it stands, and where it stands first is its home.
  for (std::size_t i = 0; i < world.agv_count(); ++i) {
    const AgvSnapshot a = world.agv(i);
    homes_[i] = a.node;
    for (const NodeIndex n : {a.node, a.to_node}) {
      if (n != kNoNode) table_.reserve_standing(i, n, {world.now_s(), kForever_s});
    }
  }
  fleet_registered_ = true;
}

bool EcoPolicy::follows_plan(AgvPlan& p, const DecisionContext& ctx, double now_s) {
  if (p.broken || ctx.refused_to != kNoNode) return false;
  if (p.goal != ctx.goal) {
    // The next leg of the chain, reserved with the one before: take it up
    // when the AGV stands at its start.
    if (p.chain.empty() || p.chain.front().goal() != ctx.goal ||
        p.chain.front().steps.front().node != ctx.node) {
      return false;
    }
    p.plan = std::move(p.chain.front());
    p.chain.erase(p.chain.begin());
    p.goal = ctx.goal;
    p.at = 0;
    ++stats_.chained;
  }
  if (!p.plan) return false;
  const auto& steps = p.plan->steps;
  if (p.at + 1 < steps.size() && steps[p.at + 1].node == ctx.node) ++p.at;
  if (steps[p.at].node != ctx.node || p.at + 1 >= steps.size()) return false;
  const double tolerance_s = config_.planner.safety_margin_s;
  return now_s <= steps[p.at].depart_s + tolerance_s && now_s + tolerance_s >= steps[p.at].arrive_s;
}

bool EcoPolicy::past_patience(AgvPlan& p, const DecisionContext& ctx, double now_s) {
  if (p.goal != ctx.goal) {
    const Route route = routes_.shortest_route(ctx.node, ctx.goal);
    const double drive_s = route.found() ? route.length_m / ctx.world->motion().max_speed_mps : 0.0;
    p.leg_since_s = now_s;
    p.leg_patience_s = std::max(config_.leg_patience_min_s, config_.leg_patience_factor * drive_s);
    p.unplanned_leg = false;
    return false;
  }
  return p.unplanned_leg || now_s - p.leg_since_s > p.leg_patience_s;
}

void EcoPolicy::break_plans_at(std::size_t agv, NodeIndex node, TimeInterval during) {
  for (const std::size_t other : agvs_reserved_during(table_, agv, node, during, config_.planner.safety_margin_s)) {
    if (other < plans_.size()) plans_[other].broken = true;
  }
}

Decision EcoPolicy::fallback(const DecisionContext& ctx, double now_s) {
  // As `reserve` (reservation_steps.hpp).
  const UnplannedStep step = unplanned_step(table_, routes_, ctx, now_s, plans_[ctx.agv].unplanned_halts,
                                            config_.halts_before_fallback);
  stats_.fallbacks += step.fell_back;
  return step.decision;
}

Decision EcoPolicy::decide(const DecisionContext& ctx) {
  assert(planner_ && "start_run comes before the first decision");
  const double now_s = ctx.world->now_s();
  if (!fleet_registered_) register_fleet(*ctx.world);
  update_table_for_decision(table_, ctx, now_s, last_forget_s_, config_.forget_every_s);
  if (ctx.phase == TaskPhase::loaded) payloads_kg_.at(ctx.agv) = ctx.payload_kg;
  AgvPlan& p = plans_.at(ctx.agv);
  if (past_patience(p, ctx, now_s)) {
    if (!p.unplanned_leg) {
      p.unplanned_leg = true;
      p.plan.reset();
      p.chain.clear();
      table_.release(ctx.agv);
      ++stats_.abandoned_legs;
    }
    return shortest_route_hop(routes_, ctx);
  }
  if (!follows_plan(p, ctx, now_s)) {
    const LegRequest leg{ctx.agv, ctx.node, ctx.heading_rad, ctx.phase, ctx.goal, ctx.payload_kg};
    const bool repair = p.plan && p.goal == ctx.goal;
    if (!repair && ctx.refused_to == kNoNode && config_.group_pause_s > 0.0 && p.paused_for != ctx.goal) {
      p.paused_for = ctx.goal;
      return Decision::halt_until(now_s + config_.group_pause_s);
    }
    std::vector<LegRequest> group;
    if (!repair) group = waiting_for_plans(*ctx.world, leg);
    if (group.empty()) {
      if (repair) ++stats_.repairs;
      plan_chain(leg, now_s, true);
    } else {
      group.insert(group.begin(), leg);
      plan_group(std::move(group), now_s);
    }
  }
  if (!p.plan) return fallback(ctx, now_s);
  const double recheck_s = config_.wait_recheck_s;
  if (recheck_s > 0.0 && p.plan->steps[p.at].depart_s - now_s > recheck_s) replan_wait(ctx, now_s);
  const PlanStep& step = p.plan->steps[p.at];
  if (now_s < step.depart_s) {
    return Decision::halt_until(recheck_s > 0.0 ? std::min(step.depart_s, now_s + recheck_s) : step.depart_s);
  }
  return Decision::go_to(p.plan->steps[p.at + 1].node);
}

void EcoPolicy::replan_wait(const DecisionContext& ctx, double now_s) {
  // The standing plan is still free for this AGV (its own reservations), so
  // the search from here finds it or something no dearer; keep the new plan
  // only when it arrives no later, so no goal or chain timing gets worse.
  const AgvPlan saved = plans_[ctx.agv];
  const double arrival_s = saved.plan->arrival_s();
  const LegRequest leg{ctx.agv, ctx.node, ctx.heading_rad, ctx.phase, ctx.goal, ctx.payload_kg};
  if (plan_chain(leg, now_s, false) && plans_[ctx.agv].plan->arrival_s() < arrival_s) {
    ++stats_.shortened_waits;
    return;
  }
  restore(leg, saved, now_s);
}

}  // namespace agvsim
