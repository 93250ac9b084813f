// Model files of a LearningPolicy: io/model_file.hpp holds the container and
// its header, the policy writes its own payload.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "agvsim/policies/learning_policy.hpp"

#include <cstdint>
#include <memory>
#include <string>

namespace agvsim {

// Writes the policy's parameters with a header for `policy_name`, the layout
// and its agent count. Throws InputError naming the file.
void save_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                const LearningPolicy& policy);
// Reads a model file into `policy` after checking that it fits the policy
// name, layout and fleet. Throws InputError naming the file.
void load_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                std::size_t agents, LearningPolicy& policy);
// A greedy learner from a model file: route-level or paper actions, shared or
// not, as the file says. Throws InputError naming the file.
std::unique_ptr<LearningPolicy> load_learner(const std::string& path, const std::string& policy_name,
                                             const Layout& layout, std::size_t agents, std::uint64_t seed);

}  // namespace agvsim
