// Creates routing policies by name, so the command line and sweeps can name them.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/policies/learning_policy.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

struct PolicyInfo {
  std::string name;
  std::string summary;  // one line for `agvsim policies`
};

// Options the learners share; each learner's own config keeps its defaults.
struct LearnerOptions {
  double epsilon = 0.1;  // eps-maddpg: probability of a uniformly random action
  bool share_parameters = false;  // maddpg: one actor and critic for the whole fleet
};

// Every policy the factory knows, in a stable order.
std::vector<PolicyInfo> list_policies();
// Throws std::invalid_argument naming the known policies when `name` is unknown.
std::unique_ptr<RoutingPolicy> make_policy(std::string_view name, const Layout& layout,
                                           std::uint64_t seed);
// True for the policies that learn (qlearning, maddpg, eps-maddpg).
bool is_learning_policy(std::string_view name);
// A fresh (untrained) learner; throws std::invalid_argument for other names.
std::unique_ptr<LearningPolicy> make_learning_policy(std::string_view name, const Layout& layout,
                                                     std::uint64_t seed,
                                                     const LearnerOptions& options = {});

}  // namespace agvsim
