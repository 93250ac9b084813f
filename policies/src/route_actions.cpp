// Route-level actions; see route_actions.hpp for the model and references.
#include "agvsim/policies/route_actions.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace agvsim {

std::string_view to_string(RouteAction action) {
  switch (action) {
    case RouteAction::route_1: return "route_1";
    case RouteAction::queue: return "queue";
    case RouteAction::wait_short: return "wait_short";
    case RouteAction::route_2: return "route_2";
    case RouteAction::route_3: return "route_3";
    case RouteAction::wait_long: return "wait_long";
    case RouteAction::step_aside: return "step_aside";
  }
  return "?";
}

std::array<double, kRouteActionCount> route_prior_m(const RouteChoice& choice,
                                                     const RouteActionConfig& config) {
  std::array<double, kRouteActionCount> prior{};
  for (std::size_t a = 0; a < prior.size(); ++a) {
    const RouteOption& o = choice.options[a];
    if (!o.valid) continue;  // masked anyway; kept finite for the networks
    switch (static_cast<RouteAction>(a)) {
      case RouteAction::queue: prior[a] = config.queue_prior_m; break;
      case RouteAction::wait_short: prior[a] = config.wait_short_s; break;
      case RouteAction::wait_long: prior[a] = config.wait_long_s; break;
      default: prior[a] = o.extra_m; break;
    }
  }
  return prior;
}

DecisionContext context_where_it_stands(const WorldView& world, std::size_t agv, double payload_kg) {
  const AgvSnapshot me = world.agv(agv);
  DecisionContext ctx;
  ctx.agv = agv;
  ctx.node = me.node;
  ctx.heading_rad = me.heading_rad;
  ctx.phase = me.phase;
  ctx.goal = me.goal;
  ctx.payload_kg = payload_kg;
  ctx.world = &world;
  return ctx;
}

RouteAction first_valid(const RouteChoice& choice) {
  for (int a = 0; a < kRouteActionCount; ++a) {
    if (choice.options[static_cast<std::size_t>(a)].valid) return static_cast<RouteAction>(a);
  }
  assert(false && "choose_from always leaves an action");
  return RouteAction::wait_short;
}

RouteActionSpace::RouteActionSpace(const Layout& layout, RouteActionConfig config)
    : layout_(&layout), config_(config), cost_to_go_(layout, config.turn_penalty) {}

void RouteActionSpace::start_run(std::size_t agvs) { clocks_.assign(agvs, WaitClock{}); }

void RouteActionSpace::look_ahead(const DecisionContext& ctx, RouteOption& option) {
  const WorldView& world = *ctx.world;
  NodeIndex previous = ctx.node;
  NodeIndex at = option.next;
  for (std::size_t step = 0; step < config_.lookahead_nodes && at != kNoNode; ++step) {
    const auto arc_in = layout_->arc_between(previous, at);
    if (const auto holder = world.node_holder(at); holder && *holder != ctx.agv) {
      ++option.occupied_ahead;
      const bool narrow = arc_in && layout_->aisle(arc_in->aisle).lanes <= 1;
      if (narrow && world.agv(*holder).to_node == previous) option.oncoming = true;
    }
    if (at == ctx.goal) break;
    const double heading = heading_rad(layout_->node(previous).position, layout_->node(at).position);
    NodeIndex best = kNoNode;
    double best_cost = kUnreachable;
    for (const Arc& arc : layout_->arcs_from(at)) {
      const double c = cost_to_go_.cost_via(at, heading, arc, ctx.goal);
      if (c < best_cost) best_cost = c, best = arc.to;
    }
    previous = at;
    at = best;
  }
}

RouteChoice RouteActionSpace::choose_from(const DecisionContext& ctx) {
  assert(ctx.world != nullptr && ctx.agv < clocks_.size());
  const WorldView& world = *ctx.world;
  RouteChoice choice;
  WaitClock& clock = clocks_[ctx.agv];
  if (clock.node != ctx.node) clock = WaitClock{ctx.node, world.now_s()};
  choice.waited_s = world.now_s() - clock.since_s;

  struct Ranked {
    Arc arc;
    double cost_m;
  };
  std::vector<Ranked> ranked;
  for (const Arc& arc : layout_->arcs_from(ctx.node)) {
    const double c = cost_to_go_.cost_via(ctx.node, ctx.heading_rad, arc, ctx.goal);
    if (std::isfinite(c)) ranked.push_back({arc, c});
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const Ranked& a, const Ranked& b) { return a.cost_m < b.cost_m; });
  if (!ranked.empty()) choice.best_cost_m = ranked.front().cost_m;

  constexpr std::array<RouteAction, 3> kRoutes = {RouteAction::route_1, RouteAction::route_2,
                                                  RouteAction::route_3};
  for (std::size_t k = 0; k < kRoutes.size() && k < ranked.size(); ++k) {
    RouteOption& o = choice.options[static_cast<std::size_t>(kRoutes[k])];
    o.next = ranked[k].arc.to;
    o.cost_m = ranked[k].cost_m;
    o.extra_m = ranked[k].cost_m - choice.best_cost_m;
    o.valid = world.can_move(ctx.agv, o.next);
    look_ahead(ctx, o);
  }
  const RouteOption& route_1 = choice.option(RouteAction::route_1);
  if (route_1.next != kNoNode && !route_1.valid) {
    RouteOption& q = choice.options[static_cast<std::size_t>(RouteAction::queue)];
    q = route_1;
    q.valid = true;
  }

  // Step aside: a free neighbour off route 1 where others can pass (a bay,
  // else a branch), nearest to the goal among equals.
  int best_rank = -1;
  for (const Ranked& r : ranked) {
    if (r.arc.to == route_1.next || !world.can_move(ctx.agv, r.arc.to)) continue;
    const NodeKind kind = layout_->node(r.arc.to).kind;
    const bool bay = kind == NodeKind::halt || kind == NodeKind::park;
    const bool branch = layout_->arcs_from(r.arc.to).size() >= 3;
    const int rank = bay ? 2 : branch ? 1 : 0;
    if (rank > best_rank) {  // ranked is sorted by cost, so the first of a rank is the nearest
      best_rank = rank;
      RouteOption& s = choice.options[static_cast<std::size_t>(RouteAction::step_aside)];
      s.next = r.arc.to;
      s.cost_m = r.cost_m;
      s.extra_m = r.cost_m - choice.best_cost_m;
      s.valid = true;
      look_ahead(ctx, s);
    }
  }

  const bool may_wait = choice.waited_s < config_.max_timed_wait_s;
  const bool anything_else = std::any_of(choice.options.begin(), choice.options.end(),
                                         [](const RouteOption& o) { return o.valid; });
  for (const RouteAction w : {RouteAction::wait_short, RouteAction::wait_long}) {
    choice.options[static_cast<std::size_t>(w)].valid = may_wait || !anything_else;
  }

  for (std::size_t j = 0; j < world.agv_count(); ++j) {
    if (j != ctx.agv && world.agv(j).goal == ctx.goal) ++choice.goal_queue;
  }
  return choice;
}

Decision RouteActionSpace::decision(const RouteChoice& choice, RouteAction action,
                                    const DecisionContext& ctx) const {
  if (!choice.valid(action)) {
    // Only without masking (the ablation): a blocked way is driven at (and
    // refused), a way that does not exist is the paper's "forward" into nothing.
    const NodeIndex next = choice.option(action).next;
    return next != kNoNode ? Decision::go_to(next) : Decision::act(Action::forward);
  }
  switch (action) {
    case RouteAction::wait_short: return Decision::halt_until(ctx.world->now_s() + config_.wait_short_s);
    case RouteAction::wait_long: return Decision::halt_until(ctx.world->now_s() + config_.wait_long_s);
    default: return Decision::go_to(choice.option(action).next);
  }
}

}  // namespace agvsim
