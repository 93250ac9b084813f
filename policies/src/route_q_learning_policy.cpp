// Route-level tabular Q-learning; see route_q_learning_policy.hpp.
#include "agvsim/policies/route_q_learning_policy.hpp"

#include "agvsim/policies/route_features.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace agvsim {

RouteQLearningPolicy::RouteQLearningPolicy(const Layout& layout, RouteQLearningConfig config)
    : layout_(&layout), config_(config), rng_(config.seed), actions_(layout, config.actions),
      reward_(layout, config.reward) {
  if (config_.share_parameters) tables_.resize(1);
}

void RouteQLearningPolicy::start_run(const WorldView& world) {
  world_ = &world;
  energy_ = world.energy();
  reward_.start_run(world);
  actions_.start_run(world.agv_count());
  if (!config_.share_parameters && tables_.size() != world.agv_count()) {
    // Greedy play of a per-AGV model needs its own fleet; training may grow
    // it (a curriculum adds AGVs, each with a fresh table).
    if (!training_ && !tables_.empty()) {
      throw std::invalid_argument("this qlearning policy has one table per AGV for " + std::to_string(tables_.size()) +
                                  " AGVs, not " + std::to_string(world.agv_count()));
    }
    if (tables_.size() < world.agv_count()) tables_.resize(world.agv_count());
  }
  steps_.assign(world.agv_count(), AgentStep{});
  episode_reward_ = 0.0;
  epsilon_ = training_ ? std::max(config_.epsilon_min,
                                  config_.epsilon_start * std::pow(config_.epsilon_decay_per_episode,
                                                                   static_cast<double>(training_episodes_)))
                       : 0.0;
}

void RouteQLearningPolicy::end_run(const WorldView& /*world*/) {
  steps_.assign(steps_.size(), AgentStep{});
  world_ = nullptr;
  if (training_) ++training_episodes_;
}

RouteQLearningPolicy::QTable& RouteQLearningPolicy::table(std::size_t agv) {
  return tables_.at(config_.share_parameters ? 0 : agv);
}

std::array<double, kRouteActionCount> RouteQLearningPolicy::prior_q(const RouteChoice& choice,
                                                                     double payload_kg) const {
  std::array<double, kRouteActionCount> q{};
  if (!config_.use_prior) return q;
  // The reward of one metre of driving: its energy in reward units, or Eq. 4's position weight.
  const double per_m = reward_per_m(config_.reward, energy_, payload_kg);
  const auto prior = route_prior_m(choice, config_.actions);
  for (std::size_t a = 0; a < q.size(); ++a) q[a] = -prior[a] * per_m;
  return q;
}

RouteQLearningPolicy::ActionValues RouteQLearningPolicy::q_values(std::size_t agv, const RouteChoice& choice,
                                                                  TaskPhase phase, double payload_kg) {
  ActionValues q = prior_q(choice, payload_kg);
  const QTable& t = table(agv);
  if (const auto it = t.find(discrete_key(choice, phase)); it != t.end()) {
    for (std::size_t a = 0; a < q.size(); ++a) q[a] += it->second.delta[a];
  }
  return q;
}

std::vector<int> RouteQLearningPolicy::allowed(const RouteChoice& choice) const {
  std::vector<int> out;
  for (int a = 0; a < kRouteActionCount; ++a) {
    if (!config_.mask_actions || choice.options[static_cast<std::size_t>(a)].valid) out.push_back(a);
  }
  assert(!out.empty());
  return out;
}

std::vector<int> RouteQLearningPolicy::greedy_candidates(std::size_t agv, const RouteChoice& choice,
                                                         std::uint64_t key, const ActionValues& prior) const {
  const std::vector<int> all = allowed(choice);
  if (config_.min_visits == 0) return all;
  int baseline = all.front();  // the prior's choice, ties to the first
  for (const int a : all) {
    if (prior[static_cast<std::size_t>(a)] > prior[static_cast<std::size_t>(baseline)]) baseline = a;
  }
  const QTable& t = tables_.at(config_.share_parameters ? 0 : agv);
  const auto it = t.find(key);
  if (it == t.end() || it->second.visits[static_cast<std::size_t>(baseline)] < config_.min_visits) return {baseline};
  std::vector<int> out;
  for (const int a : all) {
    if (a == baseline || it->second.visits[static_cast<std::size_t>(a)] >= config_.min_visits) out.push_back(a);
  }
  return out;
}

double RouteQLearningPolicy::target(double reward, double duration_s, const ActionValues& next,
                                    const std::vector<int>& next_allowed) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const int a : next_allowed) best = std::max(best, next[static_cast<std::size_t>(a)]);
  return reward + reward_.discount(duration_s) * best;
}

int RouteQLearningPolicy::choose(const ActionValues& q, const RouteChoice& choice, const std::vector<int>& candidates) {
  if (epsilon_ > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < epsilon_) {
    const std::vector<int> all = allowed(choice);
    return all[std::uniform_int_distribution<std::size_t>(0, all.size() - 1)(rng_)];
  }
  // Ties go to the first candidate (RouteAction order), so greedy play is deterministic.
  int best = candidates.front();
  for (const int a : candidates) {
    if (q[static_cast<std::size_t>(a)] > q[static_cast<std::size_t>(best)]) best = a;
  }
  return best;
}

void RouteQLearningPolicy::learn(std::size_t agv, AgentStep& step, double target_value) {
  Entry& e = table(agv)[step.key];
  const auto a = static_cast<std::size_t>(step.action);
  e.delta[a] += config_.learning_rate * (target_value - (step.prior_q + e.delta[a]));
  ++e.visits[a];
}

Decision RouteQLearningPolicy::decide(const DecisionContext& ctx) {
  assert(ctx.world != nullptr && ctx.agv < steps_.size());
  // The engine refused the move just chosen: `queue` asked for that, so wait there.
  if (ctx.refused_to != kNoNode) return Decision::go_to(ctx.refused_to);
  const RouteChoice choice = actions_.choose_from(ctx);
  // An open step carries on through the stretch (its reward keeps adding up).
  if (config_.actions.decide_only_when_contested && choice.way_clear()) {
    return actions_.decision(choice, RouteAction::route_1, ctx);
  }
  const std::array<double, kRouteActionCount> prior = prior_q(choice, ctx.payload_kg);
  const std::uint64_t key = discrete_key(choice, ctx.phase);
  const ActionValues q = q_values(ctx.agv, choice, ctx.phase, ctx.payload_kg);
  const std::vector<int> candidates = greedy_candidates(ctx.agv, choice, key, prior);
  AgentStep& step = steps_[ctx.agv];
  const double now = ctx.world->now_s();
  const double potential =
      route_potential(config_.reward, choice.best_cost_m, reward_per_m(config_.reward, energy_, ctx.payload_kg));
  if (training_ && step.open && step.observed) {
    const double discount = reward_.discount(now - step.decided_s);
    learn(ctx.agv, step, target(step.reward + discount * potential - step.potential, now - step.decided_s, q, candidates));
  }
  const int action = choose(q, choice, candidates);
  step = AgentStep{true, key, action, prior[static_cast<std::size_t>(action)], 0.0, false, now, ctx.payload_kg, potential};
  const auto chosen = static_cast<RouteAction>(action);
  return actions_.decision(choice, chosen, ctx);
}

double RouteQLearningPolicy::bootstrap_value(std::size_t agv, double payload_kg) {
  const AgvSnapshot me = world_->agv(agv);
  if (me.goal == kNoNode || me.node == kNoNode || me.node == me.goal) return 0.0;
  const DecisionContext ctx = context_where_it_stands(*world_, agv, payload_kg);
  const RouteChoice choice = actions_.choose_from(ctx);
  const ActionValues q = q_values(agv, choice, ctx.phase, payload_kg);
  double best = -std::numeric_limits<double>::infinity();
  const double potential = route_potential(config_.reward, choice.best_cost_m, reward_per_m(config_.reward, energy_, payload_kg));
  for (const int a : greedy_candidates(agv, choice, discrete_key(choice, ctx.phase), prior_q(choice, payload_kg))) {
    best = std::max(best, q[static_cast<std::size_t>(a)]);
  }
  return potential + best;
}

void RouteQLearningPolicy::observe(const Transition& t) {
  if (t.agv >= steps_.size()) return;
  AgentStep& step = steps_[t.agv];
  if (!step.open) return;
  const double r = reward_.reward(t, step.payload_kg);
  episode_reward_ += r;
  step.reward += r;
  step.observed = true;
  if (!t.episode_done) return;
  if (training_) {
    const double now = world_->now_s();
    // Cut short with work left: the state is not terminal, so its value (and
    // potential) is bootstrapped; a terminal state is worth 0 and has Phi = 0.
    const double next = t.truncated ? reward_.discount(now - step.decided_s) * bootstrap_value(t.agv, step.payload_kg)
                                    : 0.0;
    learn(t.agv, step, step.reward + next - step.potential);
  }
  step = AgentStep{};
}

}  // namespace agvsim
