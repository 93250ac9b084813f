#include "agvsim/runner/run_spec.hpp"

#include "agvsim/policies/registry.hpp"

#include <string>

namespace agvsim {

bool is_shift(const RunSpec& spec) { return !spec.orders.empty() || spec.orders_per_seed.has_value(); }

double default_max_sim_time_s(const RunSpec& spec) {
  if (spec.max_sim_time_s) return *spec.max_sim_time_s;
  return is_learning_policy(spec.policy) && !is_shift(spec) ? kLearnerMaxSimTimeS : SimulationConfig{}.max_sim_time_s;
}

std::string seed_changes(const RunSpec& spec) {
  std::string changes;
  const auto add = [&changes](std::string_view what) {
    changes += changes.empty() ? "" : ", ";
    changes += what;
  };
  if (spec.orders_per_seed) add("orders");
  if (spec.shift.mtbf_h > 0.0) add("breakdowns");
  // A learner trained in the run draws its training and exploration from
  // the seed; one evaluated from a model file or untrained is greedy.
  if (is_learning_policy(spec.policy) && spec.model.empty() && spec.training.episodes > 0) {
    add("training, exploration");
  }
  // A planner with a random search of its own (eco's neighbourhoods) draws it from the seed.
  const PolicyInfo* info = find_policy(spec.policy);
  if (info != nullptr && !info->learns && !info->seed_changes.starts_with("nothing")) add("planning search");
  return changes.empty() ? "nothing" : changes;
}

}  // namespace agvsim
