#include "agvsim/policies/registry.hpp"

#include "agvsim/policies/dstar_lite_policy.hpp"
#include "agvsim/policies/eco_policy.hpp"
#include "agvsim/policies/maddpg_policy.hpp"
#include "agvsim/policies/q_learning_policy.hpp"
#include "agvsim/policies/reserve_policy.hpp"
#include "agvsim/policies/route_maddpg_policy.hpp"
#include "agvsim/policies/route_q_learning_policy.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <stdexcept>

namespace agvsim {

std::string_view to_string(LearnerActions actions) {
  return actions == LearnerActions::paper ? "paper" : "route";
}

std::optional<LearnerActions> parse_learner_actions(std::string_view text) {
  if (text == "route") return LearnerActions::route;
  if (text == "paper") return LearnerActions::paper;
  return std::nullopt;
}

namespace {

std::unique_ptr<LearningPolicy> make_route_learner(std::string_view name, const Layout& layout, std::uint64_t seed,
                                                   const LearnerOptions& options) {
  if (name == "qlearning") {
    RouteQLearningConfig config;
    config.seed = seed;
    config.reward.kind = options.reward;
    config.mask_actions = options.mask_actions;
    config.use_prior = options.use_prior;
    config.share_parameters = options.share_parameters.value_or(true);
    return std::make_unique<RouteQLearningPolicy>(layout, config);
  }
  RouteMaddpgConfig config;
  config.seed = seed;
  config.reward.kind = options.reward;
  config.mask_actions = options.mask_actions;
  config.use_prior = options.use_prior;
  config.share_parameters = options.share_parameters.value_or(true);
  config.epsilon = name == "eps-maddpg" ? options.epsilon : 0.0;
  return std::make_unique<RouteMaddpgPolicy>(layout, config, std::string(name));
}

}  // namespace

std::unique_ptr<LearningPolicy> make_learning_policy(std::string_view name, const Layout& layout,
                                                     std::uint64_t seed,
                                                     const LearnerOptions& options) {
  if (!is_learning_policy(name)) {
    throw std::invalid_argument("'" + std::string(name) + "' is not a learning policy");
  }
  if (options.actions == LearnerActions::route) return make_route_learner(name, layout, seed, options);
  if (name == "qlearning") {
    QLearningConfig config;
    config.seed = seed;
    return std::make_unique<QLearningPolicy>(layout, config);
  }
  if (name == "maddpg" || name == "eps-maddpg") {
    MaddpgPolicyConfig config;
    config.seed = seed;
    config.maddpg.share_parameters = options.share_parameters.value_or(false);
    config.epsilon = name == "eps-maddpg" ? options.epsilon : 0.0;
    return std::make_unique<MaddpgPolicy>(layout, config, std::string(name));
  }
  throw std::invalid_argument("'" + std::string(name) + "' is not a learning policy");
}

namespace {

template <typename Policy>
std::unique_ptr<RoutingPolicy> make_planner(std::string_view, const Layout& layout, std::uint64_t,
                                            const LearnerOptions&) {
  return std::make_unique<Policy>(layout);
}

std::unique_ptr<RoutingPolicy> make_eco(std::string_view, const Layout& layout, std::uint64_t seed,
                                        const LearnerOptions& options) {
  EcoPolicyConfig config;
  config.seed = seed;
  config.time_weight_j_per_s = options.time_weight_j_per_s;
  if (options.plan_budget_iterations) config.plan_budget_iterations = *options.plan_budget_iterations;
  return std::make_unique<EcoPolicy>(layout, config);
}

std::unique_ptr<RoutingPolicy> make_learner(std::string_view name, const Layout& layout, std::uint64_t seed,
                                            const LearnerOptions& options) {
  return make_learning_policy(name, layout, seed, options);
}

constexpr std::string_view kPlannerSeed = "nothing (deterministic)";
constexpr std::string_view kLearnerSeed = "training, exploration";

}  // namespace

std::vector<PolicyInfo> list_policies() {
  return {
      {"shortest", "A* on distance with a turn penalty; waits when blocked", false, kPlannerSeed,
       &make_planner<ShortestPolicy>},
      {"dstar-lite", "D* Lite per AGV; replans incrementally around a blocked node (Koenig & Likhachev 2002)",
       false, kPlannerSeed, &make_planner<DStarLitePolicy>},
      {"qlearning", "tabular Q-learning over route-level actions, one table for the fleet, energy reward; train first",
       true, kLearnerSeed, &make_learner},
      {"maddpg", "MADDPG (Lowe et al. 2017): shared actor, critic over the AGV and its nearest AGVs; train first",
       true, kLearnerSeed, &make_learner},
      {"eps-maddpg", "the paper's epsilon-greedy MADDPG (Algorithm 1), epsilon 0.1 by default; train first", true,
       kLearnerSeed, &make_learner},
      {"reserve",
       "prioritised planning in a space-time reservation table with safe intervals (Silver 2005; Phillips & "
       "Likhachev 2011)",
       false, kPlannerSeed, &make_planner<ReservePolicy>},
      {"eco",
       "energy-minimising fleet planner: safe-interval plans costed in joules, whole-fleet improvement by "
       "large neighbourhood search (Li et al. 2021)",
       false, "the large neighbourhood search's random neighbourhoods", &make_eco},
  };
}

const PolicyInfo* find_policy(std::string_view name) {
  // The table is a handful of rows of literals: built once, read-only after.
  static const std::vector<PolicyInfo> table = list_policies();
  for (const PolicyInfo& p : table) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::vector<std::string> policy_names() {
  std::vector<std::string> names;
  for (const PolicyInfo& p : list_policies()) names.emplace_back(p.name);
  return names;
}

std::string policy_names_text() {
  std::string known;
  for (const PolicyInfo& p : list_policies()) known += (known.empty() ? "" : ", ") + std::string(p.name);
  return known;
}

std::string learning_policy_names_text() {
  std::string known;
  for (const PolicyInfo& p : list_policies()) {
    if (p.learns) known += (known.empty() ? "" : ", ") + std::string(p.name);
  }
  return known;
}

bool is_learning_policy(std::string_view name) {
  const PolicyInfo* p = find_policy(name);
  return p != nullptr && p->learns;
}

std::unique_ptr<RoutingPolicy> make_policy(std::string_view name, const Layout& layout,
                                           std::uint64_t seed, const LearnerOptions& options) {
  const PolicyInfo* p = find_policy(name);
  if (p == nullptr) {
    throw std::invalid_argument("unknown policy '" + std::string(name) + "' (known: " + policy_names_text() + ")");
  }
  return p->make(name, layout, seed, options);
}

}  // namespace agvsim
