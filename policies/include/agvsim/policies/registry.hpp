// Creates routing policies by name, so the command line and sweeps can name them.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/policies/learning_policy.hpp"
#include "agvsim/policies/route_reward.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {


// Options the learners share, and the planners' few (eco's, at the end); each
// policy's own config keeps its defaults.
enum class LearnerActions : std::uint8_t { route, paper };
std::string_view to_string(LearnerActions actions);
std::optional<LearnerActions> parse_learner_actions(std::string_view text);

struct LearnerOptions {
  double epsilon = 0.1;  // eps-maddpg: probability of a uniformly random action
  // route: route-level actions (route_actions.hpp, the default); paper: the
  // paper's five motions (q_learning_policy.hpp, maddpg_policy.hpp).
  LearnerActions actions = LearnerActions::route;
  // Route-level learners only: the reward, and the ablations of docs/learning.md.
  RewardKind reward = RewardKind::energy;
  bool mask_actions = true;
  bool use_prior = true;
  // One table / actor and critic for the whole fleet; unset: the mode's
  // default (route: shared; paper: one per AGV, as the paper).
  std::optional<bool> share_parameters;
  // eco only (eco_policy.hpp): joules a second of lead time is worth, and the
  // large neighbourhood search's rounds per planning (unset: its default).
  double time_weight_j_per_s = 0.0;
  std::optional<std::size_t> plan_budget_iterations;
};

// One row of the policy table: everything `agvsim policies`, --help, error
// messages, sweeps and the run pipeline need to know about a policy.
struct PolicyInfo {
  std::string_view name;
  std::string_view summary;  // one line for `agvsim policies`
  bool learns = false;
  // What the run's seed changes in the policy itself (the scenario's random
  // streams, breakdowns and generated orders, come on top).
  std::string_view seed_changes;
  std::unique_ptr<RoutingPolicy> (*make)(std::string_view name, const Layout& layout, std::uint64_t seed,
                                         const LearnerOptions& options) = nullptr;
};

// Every policy, in a stable order: the one table the names are read from.
std::vector<PolicyInfo> list_policies();
// The policy's row, or null for a name no policy has.
const PolicyInfo* find_policy(std::string_view name);
// "shortest, dstar-lite, ..." for messages and --help; the learners alone.
std::string policy_names_text();
std::string learning_policy_names_text();
std::vector<std::string> policy_names();
// Throws std::invalid_argument naming the known policies when `name` is unknown.
std::unique_ptr<RoutingPolicy> make_policy(std::string_view name, const Layout& layout,
                                           std::uint64_t seed, const LearnerOptions& options = {});
// True for the policies that learn (qlearning, maddpg, eps-maddpg).
bool is_learning_policy(std::string_view name);
// A fresh (untrained) learner; throws std::invalid_argument for other names.
std::unique_ptr<LearningPolicy> make_learning_policy(std::string_view name, const Layout& layout,
                                                     std::uint64_t seed,
                                                     const LearnerOptions& options = {});

}  // namespace agvsim
