// `eco`'s planning: an AGV's chain of legs under the energy objective
// (SIPP, Phillips & Likhachev 2011, with PlanEnergy), a group of AGVs in an
// energy-chosen priority order (Silver 2005), then large neighbourhood search
// over the group (Li, Chen, Harabor, Stuckey, Koenig, "Anytime Multi-Agent
// Path Finding via Large Neighborhood Search", IJCAI 2021): random
// neighbourhoods, replanned in random order, kept when cheaper.
#include "agvsim/policies/eco_policy.hpp"

#include "reservation_steps.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <functional>
#include <numeric>
#include <queue>
#include <utility>

namespace agvsim {
namespace {

// The cost LNS gives an AGV left without a plan: worse than any plan, so a
// neighbourhood that loses one is never kept.
constexpr double kNoPlanCost_j = 1e15;

}  // namespace

PlanEnergy EcoPolicy::energy_for(double payload_kg) const {
  assert(energy_ && "start_run copies the run's energy model");
  return PlanEnergy{*energy_, payload_kg, config_.time_weight_j_per_s};
}

double EcoPolicy::service_s(TaskPhase phase) const { return service_hold_s(planner_->motion(), phase); }

std::optional<TimedPlan> EcoPolicy::search(const PlanRequest& request) {
  auto plan = planner_->plan(request, table_);
  stats_.expansions += planner_->last_expansions();
  if (!plan) ++stats_.failed_searches;
  return plan;
}

NodeIndex EcoPolicy::exit_node(NodeIndex from) {
  std::optional<NodeIndex>& known = exit_nodes_.at(from);
  if (!known) known = wide_aisle_exit(*layout_, table_, from);
  return *known;
}

bool EcoPolicy::plan_chain(const LegRequest& leg, double now_s, bool may_stand_over) {
  table_.release(leg.agv);
  AgvPlan& p = plans_[leg.agv];
  AgvPlan fresh;
  fresh.goal = leg.goal;
  fresh.unplanned_halts = p.goal == leg.goal ? p.unplanned_halts : 0;
  fresh.leg_since_s = p.leg_since_s;
  fresh.leg_patience_s = p.leg_patience_s;
  fresh.patience_set = p.goal == leg.goal && p.patience_set;
  fresh.paused_for = p.paused_for;
  p = std::move(fresh);
  const double service = service_s(leg.phase);
  const double hold_s = service == kForever_s ? kForever_s : service + config_.departure_window_s;
  PlanRequest request{leg.agv, leg.node, leg.heading_rad, now_s, leg.goal, hold_s};
  request.energy = energy_for(leg.phase == TaskPhase::loaded ? leg.payload_kg : 0.0);
  auto plan = search(request);
  bool over_later_plans = false;
  if (!plan && may_stand_over) {
    request.stand_until_leaving = true;
    plan = search(request);
    over_later_plans = plan.has_value();
  }
  const double margin_s = config_.planner.safety_margin_s;
  if (!plan || !reserve_plan(table_, *layout_, *plan, leg.agv, margin_s)) {
    assert(!plan && "the planner only returns plans that fit the table");
    table_.release(leg.agv);
    table_.reserve_standing(leg.agv, leg.node, table_.standing_interval(leg.node, now_s, leg.agv));
    return false;
  }
  if (over_later_plans) break_plans_at(leg.agv, leg.node, {now_s, plan->steps.front().cleared_s});
  p.cost_j = plan->cost_j;
  if (!p.patience_set) {
    p.leg_patience_s = std::max(p.leg_patience_s,
                                plan->arrival_s() - p.leg_since_s + config_.leg_patience_min_s);
    p.patience_set = true;
  }
  if (service != kForever_s) {
    // The chain it can infer (see eco_policy.hpp): home after an unload,
    // else the way out of the aisle after a load.
    const NodeIndex home = homes_.at(leg.agv);
    const bool goes_home = leg.phase == TaskPhase::loaded && home != kNoNode && home != leg.goal;
    PlanRequest next{leg.agv, leg.goal, plan->goal_heading_rad, plan->arrival_s() + service,
                     goes_home ? home : exit_node(leg.goal), goes_home ? kForever_s : 0.0};
    next.energy = energy_for(leg.phase == TaskPhase::to_load ? payloads_kg_.at(leg.agv) : 0.0);
    auto after = next.goal == leg.goal ? std::nullopt : search(next);
    if (!after && goes_home) {
      next.goal = exit_node(leg.goal);
      next.goal_hold_s = 0.0;
      after = next.goal == leg.goal ? std::nullopt : search(next);
    }
    if (after) {
      const bool reserved = reserve_plan(table_, *layout_, *after, leg.agv, margin_s);
      assert(reserved && "the planner only returns plans that fit the table");
      static_cast<void>(reserved);
      p.cost_j += after->cost_j;
      p.chain.push_back(std::move(*after));
    }
  }
  p.plan = std::move(plan);
  ++stats_.plans;
  return true;
}

std::vector<EcoPolicy::LegRequest> EcoPolicy::waiting_for_plans(const WorldView& world,
                                                                const LegRequest& asking) const {
  std::vector<LegRequest> group;
  for (std::size_t i = 0; i < world.agv_count(); ++i) {
    if (i == asking.agv) continue;
    const AgvSnapshot a = world.agv(i);
    const bool standing = a.activity == AgvActivity::idle || a.activity == AgvActivity::halted;
    if (!standing || a.node == kNoNode || a.to_node != kNoNode || a.goal == kNoNode) continue;
    const AgvPlan& p = plans_[i];
    if (p.unplanned_leg && p.goal == a.goal) continue;  // past its livelock bound
    const bool planned = !p.broken && ((p.plan && p.goal == a.goal) ||
                                       (!p.chain.empty() && p.chain.front().goal() == a.goal));
    if (planned) continue;
    group.push_back({i, a.node, a.heading_rad, a.phase, a.goal, payloads_kg_[i]});
  }
  return group;
}

double EcoPolicy::lower_bound_j(const LegRequest& leg) {
  const Route route = routes_.shortest_route(leg.node, leg.goal);
  if (!route.found()) return 0.0;
  const double payload = leg.phase == TaskPhase::loaded ? leg.payload_kg : 0.0;
  return energy_->drive_j(route.length_m, planner_->motion().max_speed_mps, payload, false);
}

void EcoPolicy::restore(const LegRequest& leg, const AgvPlan& saved, double now_s) {
  table_.release(leg.agv);
  plans_[leg.agv] = saved;
  const double margin_s = config_.planner.safety_margin_s;
  // Everyone else's reservations are as they were when these plans were
  // made, so they fit again; but a broken plan (an AGV standing in its way
  // planned over it) no longer does: the AGV plans again when it decides.
  bool reserved = saved.plan && !saved.broken;
  if (reserved) {
    reserved = reserve_plan(table_, *layout_, *saved.plan, leg.agv, margin_s);
    for (const TimedPlan& after : saved.chain) {
      reserved = reserve_plan(table_, *layout_, after, leg.agv, margin_s) && reserved;
    }
  }
  if (!reserved) {
    table_.release(leg.agv);
    plans_[leg.agv].plan.reset();
    plans_[leg.agv].chain.clear();
    table_.reserve_standing(leg.agv, leg.node, table_.standing_interval(leg.node, now_s, leg.agv));
  }
}

void EcoPolicy::plan_group(std::vector<LegRequest> group, double now_s) {
  ++stats_.group_rounds;
  // Priority for energy: the dearest unhindered leg first, so the AGVs with
  // the most to lose from a detour get the direct routes (ties: AGV index).
  std::vector<double> bound_j;
  for (const LegRequest& leg : group) bound_j.push_back(lower_bound_j(leg));
  std::vector<std::size_t> order(group.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (bound_j[a] != bound_j[b]) return bound_j[a] > bound_j[b];
    return group[a].agv < group[b].agv;
  });
  for (const std::size_t k : order) plan_chain(group[k], now_s, true);

  const auto cost_of = [&](const LegRequest& leg) {
    const AgvPlan& p = plans_[leg.agv];
    return p.plan && !p.broken ? p.cost_j : kNoPlanCost_j;
  };
  const std::size_t size = std::min(config_.neighbourhood_size, group.size());
  if (size < 1 || group.size() < 2) return;
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<std::size_t> pick(group.size());
  std::iota(pick.begin(), pick.end(), std::size_t{0});
  std::vector<AgvPlan> saved;
  std::size_t stalled = 0;
  for (std::size_t it = 0; it < config_.plan_budget_iterations; ++it) {
    if (config_.lns_stall_rounds > 0 && stalled >= config_.lns_stall_rounds) break;
    if (config_.plan_budget_s > 0.0) {
      const std::chrono::duration<double> spent = std::chrono::steady_clock::now() - wall_start;
      if (spent.count() > config_.plan_budget_s) break;
    }
    ++stats_.lns_iterations;
    // A random neighbourhood (partial Fisher-Yates), replanned in that order.
    for (std::size_t k = 0; k < size; ++k) {
      std::uniform_int_distribution<std::size_t> draw(k, pick.size() - 1);
      std::swap(pick[k], pick[draw(lns_random_)]);
    }
    saved.clear();
    double before_j = 0.0;
    for (std::size_t k = 0; k < size; ++k) {
      const LegRequest& leg = group[pick[k]];
      saved.push_back(plans_[leg.agv]);
      before_j += cost_of(leg);
      table_.release(leg.agv);
    }
    // Until replanned, each stands where it is.
    for (std::size_t k = 0; k < size; ++k) {
      const LegRequest& leg = group[pick[k]];
      table_.reserve_standing(leg.agv, leg.node, {now_s, kForever_s});
    }
    double after_j = 0.0;
    for (std::size_t k = 0; k < size; ++k) {
      const LegRequest& leg = group[pick[k]];
      plan_chain(leg, now_s, false);
      after_j += cost_of(leg);
    }
    if (after_j < before_j - 1e-6) {
      ++stats_.lns_improvements;
      stalled = 0;
      continue;
    }
    ++stalled;
    for (std::size_t k = 0; k < size; ++k) table_.release(group[pick[k]].agv);
    for (std::size_t k = 0; k < size; ++k) restore(group[pick[k]], saved[k], now_s);
  }
}

}  // namespace agvsim
