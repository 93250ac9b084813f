#include "agvsim/runner/model_files.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/model_file.hpp"
#include "agvsim/policies/registry.hpp"

#include <fmt/format.h>

#include <sstream>
#include <string>

namespace agvsim {

void save_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                const LearningPolicy& policy) {
  std::ostringstream payload;
  policy.save(payload);
  ModelHeader header;
  header.policy = policy_name;
  header.layout_fingerprint = policy.portable() ? 0 : layout_fingerprint(layout);
  header.agents = policy.agent_count();
  write_model_file(path, header, payload.str());
}

void load_model(const std::string& path, const std::string& policy_name, const Layout& layout,
                std::size_t agents, LearningPolicy& policy) {
  const ModelFile model = read_model_file(path);
  check_model_fits(model, path, policy_name, layout, agents);
  std::istringstream payload(model.payload);
  try {
    policy.load(payload);
  } catch (const std::exception& e) {
    throw InputError(path, 0, fmt::format("the {} parameters cannot be read: {}", policy_name, e.what()));
  }
  if (!policy.portable() && policy.agent_count() != agents) {
    throw InputError(path, 0, fmt::format("the header says {} AGVs but the parameters are for {}", agents,
                                          policy.agent_count()));
  }
}

std::unique_ptr<LearningPolicy> load_learner(const std::string& path, const std::string& policy_name,
                                             const Layout& layout, std::size_t agents, std::uint64_t seed) {
  const ModelFile model = read_model_file(path);
  // The payload's first words say which kind of learner wrote it.
  std::istringstream head(model.payload);
  std::string magic;
  int version = 0, shared = 0;
  head >> magic >> version >> shared;
  LearnerOptions options;
  const bool route = magic.rfind("agvsim-route-", 0) == 0;
  options.actions = route ? LearnerActions::route : LearnerActions::paper;
  if (route) options.share_parameters = shared != 0;
  auto policy = make_learning_policy(policy_name, layout, seed, options);
  load_model(path, policy_name, layout, agents, *policy);
  policy->set_training(false);
  return policy;
}

}  // namespace agvsim
