#include "agvsim/runner/planner_options.hpp"

#include "agvsim/policies/eco_policy.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace agvsim {
namespace {

bool given(const PlannerOptions& o) { return o.time_weight_j_per_s || o.plan_budget_iterations; }

// The options with the policy's defaults filled in.
EcoPolicyConfig effective(const PlannerOptions& o) {
  EcoPolicyConfig config;
  if (o.time_weight_j_per_s) config.time_weight_j_per_s = *o.time_weight_j_per_s;
  if (o.plan_budget_iterations) config.plan_budget_iterations = *o.plan_budget_iterations;
  return config;
}

}  // namespace

std::string planner_option_policies_text() { return "eco"; }

bool reads_planner_options(std::string_view policy) { return policy == "eco"; }

void check_planner_options(std::string_view policy, const PlannerOptions& options) {
  if (options.time_weight_j_per_s &&
      !(std::isfinite(*options.time_weight_j_per_s) && *options.time_weight_j_per_s >= 0.0)) {
    throw std::invalid_argument(fmt::format("--time-weight (time_weight) must be a finite number >= 0 (J per s of "
                                            "lead time), not {}",
                                            *options.time_weight_j_per_s));
  }
  if (given(options) && !reads_planner_options(policy)) {
    const char* const name =
        options.time_weight_j_per_s ? "--time-weight (time_weight)" : "--plan-budget (plan_budget)";
    throw std::invalid_argument(fmt::format("{} is an option of {} only; policy '{}' does not read it", name,
                                            planner_option_policies_text(), policy));
  }
}

LearnerOptions with_planner_options(LearnerOptions options, const PlannerOptions& planner) {
  if (planner.time_weight_j_per_s) options.time_weight_j_per_s = *planner.time_weight_j_per_s;
  if (planner.plan_budget_iterations) options.plan_budget_iterations = *planner.plan_budget_iterations;
  return options;
}

std::string planner_options_label(std::string_view policy, const PlannerOptions& options) {
  if (!reads_planner_options(policy)) return {};
  const EcoPolicyConfig defaults;
  const EcoPolicyConfig used = effective(options);
  std::string label;
  if (used.time_weight_j_per_s != defaults.time_weight_j_per_s) {
    label += fmt::format("time_weight={}", used.time_weight_j_per_s);
  }
  if (used.plan_budget_iterations != defaults.plan_budget_iterations) {
    label += fmt::format("{}plan_budget={}", label.empty() ? "" : ",", used.plan_budget_iterations);
  }
  return label;
}

std::string policy_label(std::string_view policy, const PlannerOptions& options) {
  const std::string label = planner_options_label(policy, options);
  return label.empty() ? std::string(policy) : fmt::format("{}({})", policy, label);
}

KeyValues planner_option_params(std::string_view policy, const PlannerOptions& options) {
  if (!reads_planner_options(policy)) return {};
  const EcoPolicyConfig used = effective(options);
  KeyValues params{{"time_weight", fmt::format("{}", used.time_weight_j_per_s)},
                   {"plan_budget", fmt::format("{}", used.plan_budget_iterations)}};
  if (std::string label = planner_options_label(policy, options); !label.empty()) {
    params.emplace_back("policy_options", std::move(label));
  }
  return params;
}

}  // namespace agvsim
