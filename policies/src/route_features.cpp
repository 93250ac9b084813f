#include "agvsim/policies/route_features.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

namespace agvsim {
namespace {
constexpr Eigen::Index kFixedRows = 5 * kRouteActionCount + 8;
}

Eigen::Index route_feature_dim(const RouteFeatureConfig& config) {
  return kFixedRows + 5 * static_cast<Eigen::Index>(config.nearest_agvs);
}

void build_route_features(const RouteFeatureConfig& features, const RouteActionConfig& actions,
                          const RouteChoice& choice, const DecisionContext& ctx, double default_payload_kg,
                          Eigen::Ref<Eigen::VectorXd> out) {
  assert(out.size() == route_feature_dim(features));
  out.setZero();
  const auto prior = route_prior_m(choice, actions);
  const double lookahead = std::max<double>(1.0, static_cast<double>(actions.lookahead_nodes));
  for (Eigen::Index a = 0; a < kRouteActionCount; ++a) {
    const RouteOption& o = choice.options[static_cast<std::size_t>(a)];
    if (!o.valid) continue;
    out(kMaskRow + a) = 1.0;
    out(kPriorRow + a) = -prior[static_cast<std::size_t>(a)] / features.prior_temperature_m;
    out(2 * kRouteActionCount + a) = o.occupied_ahead / lookahead;
    out(3 * kRouteActionCount + a) = o.oncoming ? 1.0 : 0.0;
    out(4 * kRouteActionCount + a) = std::min(1.0, o.extra_m / features.distance_scale_m);
  }
  Eigen::Index row = 5 * kRouteActionCount;
  out(row++) = std::min(1.0, choice.waited_s / actions.max_timed_wait_s);
  out(row++) = std::isfinite(choice.best_cost_m) ? std::min(2.0, choice.best_cost_m / features.distance_scale_m) : 2.0;
  if (ctx.phase == TaskPhase::to_load) out(row) = 1.0;
  if (ctx.phase == TaskPhase::loaded) out(row + 1) = 1.0;
  if (ctx.phase == TaskPhase::returning) out(row + 2) = 1.0;
  row += 3;
  out(row++) = std::min(1.0, choice.goal_queue / 5.0);
  out(row++) = default_payload_kg > 0 ? std::min(2.0, ctx.payload_kg / default_payload_kg) : 0.0;
  out(row++) = ctx.world->state_of_charge(ctx.agv);
  assert(row == kFixedRows);

  // The nearest AGVs, by straight-line distance.
  const WorldView& world = *ctx.world;
  const Layout& layout = world.layout();
  const Point me = layout.node(ctx.node).position;
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t j = 0; j < world.agv_count(); ++j) {
    if (j == ctx.agv) continue;
    const NodeIndex n = world.agv(j).node;
    if (n == kNoNode) continue;
    near.emplace_back(distance_m(me, layout.node(n).position), j);
  }
  const std::size_t k = std::min(near.size(), features.nearest_agvs);
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
  const double c = std::cos(ctx.heading_rad), s = std::sin(ctx.heading_rad);
  for (std::size_t i = 0; i < k; ++i) {
    const AgvSnapshot other = world.agv(near[i].second);
    const Point p = layout.node(other.node).position;
    const double dx = p.x_m - me.x_m, dy = p.y_m - me.y_m;
    out(row++) = (c * dx + s * dy) / features.distance_scale_m;
    out(row++) = (-s * dx + c * dy) / features.distance_scale_m;
    const double relative = turn_angle_rad(ctx.heading_rad, other.heading_rad);
    out(row++) = std::cos(relative);
    out(row++) = std::sin(relative);
    out(row++) = other.activity == AgvActivity::moving ? 1.0 : 0.0;
  }
}

std::uint64_t discrete_key(const RouteChoice& choice, TaskPhase phase) {
  std::uint64_t key = 0;
  const auto put = [&key](std::uint64_t value, int bits) { key = (key << bits) | value; };
  for (const RouteOption& o : choice.options) put(o.valid ? 1 : 0, 1);
  for (const RouteAction r : {RouteAction::route_1, RouteAction::route_2, RouteAction::route_3}) {
    const RouteOption& o = choice.option(r);
    put(static_cast<std::uint64_t>(std::min(o.occupied_ahead, 2)), 2);
    put(o.oncoming ? 1 : 0, 1);
  }
  const double extra = choice.option(RouteAction::route_2).extra_m;
  put(extra < 2.0 ? 0 : extra < 10.0 ? 1 : 2, 2);
  const double w = choice.waited_s;
  put(w < 0.5 ? 0 : w < 5.0 ? 1 : w < 15.0 ? 2 : 3, 2);
  put(static_cast<std::uint64_t>(phase), 2);
  put(static_cast<std::uint64_t>(std::min(choice.goal_queue, 2)), 2);
  return key;
}

}  // namespace agvsim
