// Route-level MADDPG with a local centralised critic; see route_maddpg_policy.hpp.
#include "agvsim/policies/route_maddpg_policy.hpp"

#include "agvsim/policies/learning/gumbel_softmax.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace agvsim {

RouteMaddpgPolicy::RouteMaddpgPolicy(const Layout& layout, RouteMaddpgConfig config, std::string name)
    : layout_(&layout),
      config_(std::move(config)),
      name_(std::move(name)),
      rng_(config_.seed),
      actions_(layout, config_.actions),
      reward_(layout, config_.reward),
      dim_(route_feature_dim(config_.features)) {
  config_.maddpg.share_parameters = true;  // one network over the critic's slots
  config_.maddpg.mask_row = config_.mask_actions ? kMaskRow : -1;
  config_.maddpg.prior_row = config_.use_prior ? kPriorRow : -1;
  if (config_.share_parameters) ensure_learners(1);
}

RouteMaddpgPolicy::~RouteMaddpgPolicy() = default;

void RouteMaddpgPolicy::ensure_learners(std::size_t count) {
  const std::size_t slots = config_.critic_neighbours + 1;
  const std::size_t capacity =
      std::max<std::size_t>(2048, config_.snapshot_capacity / std::max<std::size_t>(1, count));
  while (learners_.size() < count) {
    Learner l;
    l.networks = std::make_unique<learning::MaddpgLearner>(slots, dim_, kRouteActionCount, config_.maddpg, rng_);
    l.experience = std::make_unique<learning::JointExperience>(
        learning::JointExperienceConfig{slots, dim_, kRouteActionCount, capacity});
    learners_.push_back(std::move(l));
  }
}

RouteMaddpgPolicy::Learner& RouteMaddpgPolicy::learner_for(std::size_t agv) {
  return learners_.at(config_.share_parameters ? 0 : agv);
}

void RouteMaddpgPolicy::start_run(const WorldView& world) {
  world_ = &world;
  reward_.start_run(world);
  const std::size_t n = world.agv_count();
  actions_.start_run(n);
  if (!config_.share_parameters) {
    // As for the per-AGV Q-tables: training may add AGVs (a curriculum), greedy play may not.
    if (!training_ && !learners_.empty() && learners_.size() != n) {
      throw std::invalid_argument("this " + name_ + " policy has one learner per AGV for " +
                                  std::to_string(learners_.size()) + " AGVs, not " + std::to_string(n));
    }
    ensure_learners(n);
  }
  agents_.assign(n, AgentState{});
  latest_observation_.setZero(dim_, static_cast<Eigen::Index>(n));
  latest_action_.setZero(kRouteActionCount, static_cast<Eigen::Index>(n));
  episode_reward_ = 0.0;
}

void RouteMaddpgPolicy::local_group(std::size_t agv, Eigen::MatrixXd& observations,
                                    Eigen::MatrixXd& actions) const {
  const auto slots = static_cast<Eigen::Index>(config_.critic_neighbours + 1);
  observations.setZero(dim_, slots);
  actions.setZero(kRouteActionCount, slots);
  observations.col(0) = latest_observation_.col(static_cast<Eigen::Index>(agv));
  actions.col(0) = latest_action_.col(static_cast<Eigen::Index>(agv));
  const Point me = layout_->node(world_->agv(agv).node).position;
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t j = 0; j < world_->agv_count(); ++j) {
    if (j != agv) near.emplace_back(distance_m(me, layout_->node(world_->agv(j).node).position), j);
  }
  const std::size_t k = std::min(near.size(), config_.critic_neighbours);
  std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
  for (std::size_t s = 0; s < k; ++s) {
    const auto j = static_cast<Eigen::Index>(near[s].second);
    observations.col(static_cast<Eigen::Index>(s + 1)) = latest_observation_.col(j);
    actions.col(static_cast<Eigen::Index>(s + 1)) = latest_action_.col(j);
  }
}

Decision RouteMaddpgPolicy::decide(const DecisionContext& ctx) {
  assert(world_ != nullptr && ctx.agv < agents_.size());
  if (ctx.refused_to != kNoNode) return Decision::go_to(ctx.refused_to);  // queue: wait there
  const auto i = static_cast<Eigen::Index>(ctx.agv);
  const RouteChoice choice = actions_.choose_from(ctx);
  build_route_features(config_.features, config_.actions, choice, ctx, world_->energy().config().default_payload_kg,
                       latest_observation_.col(i));
  if (config_.actions.decide_only_when_contested && choice.way_clear()) {
    // Not a decision of the learner's: the open transition spans the stretch.
    latest_action_.col(i).setZero();
    latest_action_(static_cast<Eigen::Index>(RouteAction::route_1), i) = 1.0;
    return actions_.decision(choice, RouteAction::route_1, ctx);
  }
  Learner& learner = learner_for(ctx.agv);
  const Eigen::MatrixXf logits = learner.networks->actor_logits(0, latest_observation_.col(i).cast<float>());
  std::vector<int> allowed;
  for (int a = 0; a < kRouteActionCount; ++a) {
    if (!config_.mask_actions || choice.options[static_cast<std::size_t>(a)].valid) allowed.push_back(a);
  }
  Eigen::Index choice_index = 0;
  if (training_ && config_.epsilon > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < config_.epsilon) {
    choice_index = allowed[std::uniform_int_distribution<std::size_t>(0, allowed.size() - 1)(rng_)];
  } else if (training_) {
    learning::gumbel_softmax(logits, config_.maddpg.gumbel_temperature, rng_).col(0).maxCoeff(&choice_index);
  } else {
    logits.col(0).maxCoeff(&choice_index);  // ties to the lowest index; masked logits never win
  }
  latest_action_.col(i).setZero();
  latest_action_(choice_index, i) = 1.0;

  AgentState& me = agents_[ctx.agv];
  const double now = world_->now_s();
  if (training_) {
    Eigen::MatrixXd o, a;
    local_group(ctx.agv, o, a);
    const auto snapshot = learner.experience->add_snapshot(o, a);
    if (me.from && me.reward) {
      learner.experience->add_transition(0, *me.from, snapshot, *me.reward, false,
                                         reward_.discount(now - me.decided_s));
      if (++learner.since_update >= config_.update_every &&
          learner.experience->transition_count(0) >= config_.min_transitions) {
        learner.since_update = 0;
        learner.experience->sample(0, config_.maddpg.batch_size, rng_, batch_);
        learner.networks->update(0, batch_, rng_);
        ++updates_;
      }
    }
    me.from = snapshot;
    me.reward.reset();
  }
  me.decided_s = now;
  me.payload_kg = ctx.payload_kg;
  const auto chosen = static_cast<RouteAction>(choice_index);
  return actions_.decision(choice, chosen, ctx);
}

void RouteMaddpgPolicy::refresh_features(std::size_t agv) {
  const AgvSnapshot me = world_->agv(agv);
  auto col = latest_observation_.col(static_cast<Eigen::Index>(agv));
  if (me.goal == kNoNode || me.node == me.goal) {
    col.setZero();
    return;
  }
  const DecisionContext ctx = context_where_it_stands(*world_, agv, agents_[agv].payload_kg);
  const RouteChoice choice = actions_.choose_from(ctx);
  build_route_features(config_.features, config_.actions, choice, ctx, world_->energy().config().default_payload_kg,
                       latest_observation_.col(static_cast<Eigen::Index>(agv)));
}

void RouteMaddpgPolicy::close(std::size_t agv, bool done) {
  AgentState& me = agents_[agv];
  if (!training_ || !me.from || !me.reward) return;
  // Cut short with work left: the next state is where the AGV stands, bootstrapped.
  if (!done) refresh_features(agv);
  Eigen::MatrixXd o, a;
  local_group(agv, o, a);
  Learner& learner = learner_for(agv);
  const auto snapshot = learner.experience->add_snapshot(o, a);
  learner.experience->add_transition(0, *me.from, snapshot, *me.reward, done,
                                     reward_.discount(world_->now_s() - me.decided_s));
  me.from.reset();
  me.reward.reset();
}

void RouteMaddpgPolicy::observe(const Transition& t) {
  AgentState& me = agents_.at(t.agv);
  const double r = reward_.reward(t, me.payload_kg);
  episode_reward_ += r;
  me.reward = me.reward.value_or(0.0) + r;
  if (t.episode_done) close(t.agv, !t.truncated);
}

void RouteMaddpgPolicy::end_run(const WorldView& /*world*/) {
  for (AgentState& a : agents_) a = AgentState{};
  world_ = nullptr;
}

}  // namespace agvsim
