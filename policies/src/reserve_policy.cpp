// Prioritised planning (Silver 2005) with SIPP (Phillips & Likhachev 2011).
#include "agvsim/policies/reserve_policy.hpp"

#include "reservation_steps.hpp"

#include <algorithm>
#include <cassert>
#include <functional>
#include <queue>
#include <utility>

namespace agvsim {
namespace {

// How much more a second in motion costs than a second standing still, in
// seconds standing still (see ReservePolicyConfig::minimise_energy).
double energy_moving_weight(const WorldView& world) {
  const EnergyModel& energy = world.energy();
  const double speed_mps = world.motion().max_speed_mps;
  // One second of driving at top speed, in joules: a power.
  const double moving_w =
      energy.drive_j(speed_mps, speed_mps, energy.config().default_payload_kg, false);
  const double stopped_w = energy.stationary_power_w();
  if (!(stopped_w > 0.0)) return 0.0;  // standing is free: earliest arrival is cheapest too
  return std::max(0.0, (moving_w - stopped_w) / stopped_w);
}

}  // namespace

ReservePolicy::ReservePolicy(const Layout& layout, ReservePolicyConfig config)
    : layout_(&layout), config_(config), table_(layout), routes_(layout) {}

void ReservePolicy::start_run(const WorldView& world) {
  table_ = ReservationTable(*layout_);
  SafeIntervalConfig planner_config = config_.planner;
  if (config_.minimise_energy) planner_config.moving_weight = energy_moving_weight(world);
  planner_ = std::make_unique<SafeIntervalPlanner>(*layout_, world.motion(), planner_config);
  plans_.assign(world.agv_count(), AgvPlan{});
  exit_nodes_.assign(layout_->node_count(), std::nullopt);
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
  if (!p.plan || p.broken || p.goal != ctx.goal || ctx.refused_to != kNoNode) return false;
  const auto& steps = p.plan->steps;
  if (p.at + 1 < steps.size() && steps[p.at + 1].node == ctx.node) ++p.at;
  if (steps[p.at].node != ctx.node || p.at + 1 >= steps.size()) return false;
  const double tolerance_s =
      config_.late_tolerance_s > 0.0 ? config_.late_tolerance_s : config_.planner.safety_margin_s;
  return now_s <= steps[p.at].depart_s + tolerance_s &&
         now_s + tolerance_s >= steps[p.at].arrive_s;
}

double ReservePolicy::service_s(TaskPhase phase) const { return service_hold_s(planner_->motion(), phase); }

NodeIndex ReservePolicy::exit_node(NodeIndex from) {
  std::optional<NodeIndex>& known = exit_nodes_.at(from);
  if (!known) known = wide_aisle_exit(*layout_, table_, from);
  return *known;
}

void ReservePolicy::reserve_exit(std::size_t agv, const TimedPlan& plan, double service_s) {
  const NodeIndex exit = exit_node(plan.goal());
  if (exit == plan.goal()) return;
  // Passing through: the next leg, planned at the exit's start, takes over.
  const PlanRequest request{agv, plan.goal(), plan.goal_heading_rad,
                            plan.arrival_s() + service_s, exit, 0.0};
  const auto way_out = search(request);
  if (!way_out) return;  // the departure window alone then
  const bool reserved =
      reserve_plan(table_, *layout_, *way_out, agv, config_.planner.safety_margin_s);
  assert(reserved && "the planner only returns plans that fit the table");
  static_cast<void>(reserved);
  ++stats_.exits;
}

std::optional<TimedPlan> ReservePolicy::search(const PlanRequest& request) {
  auto plan = planner_->plan(request, table_);
  stats_.expansions += planner_->last_expansions();
  if (!plan) ++stats_.failed_searches;
  return plan;
}

void ReservePolicy::make_plan(const DecisionContext& ctx, double now_s) {
  table_.release(ctx.agv);
  AgvPlan& p = plans_[ctx.agv];
  const std::size_t halts = p.goal == ctx.goal ? p.unplanned_halts : 0;
  AgvPlan fresh{ctx.goal, std::nullopt, 0, halts};
  fresh.leg_since_s = p.leg_since_s;
  fresh.leg_patience_s = p.leg_patience_s;
  p = fresh;
  const double service = service_s(ctx.phase);
  const double hold_s = service == kForever_s ? kForever_s : service + config_.departure_window_s;
  const PlanRequest request{ctx.agv, ctx.node, ctx.heading_rad, now_s, ctx.goal, hold_s};
  auto plan = search(request);
  bool over_later_plans = false;
  if (!plan && config_.stand_over_later_plans) {
    PlanRequest standing = request;
    standing.stand_until_leaving = true;
    plan = search(standing);
    over_later_plans = plan.has_value();
  }
  if (!plan) return;
  const bool reserved =
      reserve_plan(table_, *layout_, *plan, ctx.agv, config_.planner.safety_margin_s);
  assert(reserved && "the planner only returns plans that fit the table");
  if (!reserved) {
    table_.release(ctx.agv);
    return;
  }
  if (over_later_plans) {
    ++stats_.stood_over;
    break_plans_at(ctx.agv, ctx.node, {now_s, plan->steps.front().cleared_s});
  }
  if (config_.reserve_exit && service != kForever_s) reserve_exit(ctx.agv, *plan, service);
  p.plan = std::move(plan);
  p.unplanned_halts = 0;
  ++stats_.plans;
}

void ReservePolicy::break_plans_at(std::size_t agv, NodeIndex node, TimeInterval during) {
  for (const std::size_t other : agvs_reserved_during(table_, agv, node, during, config_.planner.safety_margin_s)) {
    if (other < plans_.size()) plans_[other].broken = true;
  }
}

Decision ReservePolicy::fallback(const DecisionContext& ctx, double now_s) {
  const UnplannedStep step = unplanned_step(table_, routes_, ctx, now_s, plans_[ctx.agv].unplanned_halts,
                                            config_.halts_before_fallback);
  stats_.unplanned_halts += step.halted;
  stats_.fallbacks += step.fell_back;
  return step.decision;
}

bool ReservePolicy::past_patience(AgvPlan& p, const DecisionContext& ctx, double now_s) {
  if (p.goal != ctx.goal) {
    // A new leg: keep the plan (make_plan replaces it) but restart the clock.
    const Route route = routes_.shortest_route(ctx.node, ctx.goal);
    const double drive_s = route.found() ? route.length_m / ctx.world->motion().max_speed_mps : 0.0;
    p.leg_since_s = now_s;
    p.leg_patience_s = std::max(config_.leg_patience_min_s, config_.leg_patience_factor * drive_s);
    p.unplanned_leg = false;
    return false;
  }
  return p.unplanned_leg || now_s - p.leg_since_s > p.leg_patience_s;
}

Decision ReservePolicy::decide(const DecisionContext& ctx) {
  assert(planner_ && "start_run comes before the first decision");
  const double now_s = ctx.world->now_s();
  if (!fleet_registered_) register_fleet(*ctx.world);
  update_table_for_decision(table_, ctx, now_s, last_forget_s_, config_.forget_every_s);
  AgvPlan& p = plans_.at(ctx.agv);
  if (past_patience(p, ctx, now_s)) {
    if (!p.unplanned_leg) {
      p.unplanned_leg = true;
      p.plan.reset();
      table_.release(ctx.agv);
      ++stats_.abandoned_legs;
    }
    return shortest_route_hop(routes_, ctx);
  }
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
