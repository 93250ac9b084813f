#include "agvsim/policies/registry.hpp"

#include "agvsim/policies/dstar_lite_policy.hpp"
#include "agvsim/policies/maddpg_policy.hpp"
#include "agvsim/policies/q_learning_policy.hpp"
#include "agvsim/policies/reserve_policy.hpp"
#include "agvsim/policies/shortest_policy.hpp"

#include <stdexcept>

namespace agvsim {

std::vector<PolicyInfo> list_policies() {
  return {
      {"shortest", "A* on distance with a turn penalty; waits when blocked"},
      {"dstar-lite", "D* Lite per AGV; replans incrementally around a blocked node (Koenig & Likhachev 2002)"},
      {"qlearning", "independent tabular Q-learning per AGV with the paper's reward (Eq. 4); train first"},
      {"maddpg", "MADDPG (Lowe et al. 2017): per-AGV actor, centralised critic, trained in the engine; train first"},
      {"eps-maddpg", "the paper's epsilon-greedy MADDPG (Algorithm 1), epsilon 0.1 by default; train first"},
      {"reserve", "prioritised planning in a space-time reservation table with safe intervals (Silver 2005; Phillips & Likhachev 2011)"},
  };
}

bool is_learning_policy(std::string_view name) {
  return name == "qlearning" || name == "maddpg" || name == "eps-maddpg";
}

std::unique_ptr<LearningPolicy> make_learning_policy(std::string_view name, const Layout& layout,
                                                     std::uint64_t seed,
                                                     const LearnerOptions& options) {
  if (name == "qlearning") {
    QLearningConfig config;
    config.seed = seed;
    return std::make_unique<QLearningPolicy>(layout, config);
  }
  if (name == "maddpg" || name == "eps-maddpg") {
    MaddpgPolicyConfig config;
    config.seed = seed;
    config.maddpg.share_parameters = options.share_parameters;
    config.epsilon = name == "eps-maddpg" ? options.epsilon : 0.0;
    return std::make_unique<MaddpgPolicy>(layout, config, std::string(name));
  }
  throw std::invalid_argument("'" + std::string(name) + "' is not a learning policy");
}

std::unique_ptr<RoutingPolicy> make_policy(std::string_view name, const Layout& layout,
                                           std::uint64_t seed) {
  if (is_learning_policy(name)) return make_learning_policy(name, layout, seed);
  if (name == "shortest") return std::make_unique<ShortestPolicy>(layout);
  if (name == "dstar-lite") return std::make_unique<DStarLitePolicy>(layout);
  if (name == "reserve") return std::make_unique<ReservePolicy>(layout);
  std::string known;
  for (const auto& p : list_policies()) known += (known.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown policy '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace agvsim
