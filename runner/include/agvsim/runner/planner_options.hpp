// The planners' own options (today eco's --time-weight and --plan-budget): which
// policies read them, their checks, and how a run records them. Runs of one
// policy under different options are different configurations, so each run
// stores the options it ran with (run_params time_weight, plan_budget) and,
// when any differs from the policy's default, policy_options
// ("time_weight=100"), which the report views append to the policy's name
// ("eco(time_weight=100)") so that such runs are never pooled.
#pragma once

#include "agvsim/io/scenario_identity.hpp"
#include "agvsim/policies/registry.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace agvsim {

// As the user gives them; unset: the policy's default.
struct PlannerOptions {
  std::optional<double> time_weight_j_per_s;  // J per s of lead time, finite and >= 0
  std::optional<std::size_t> plan_budget_iterations;  // LNS rounds per group planning
};

// The policies that read PlannerOptions, for messages ("eco").
std::string planner_option_policies_text();
bool reads_planner_options(std::string_view policy);

// std::invalid_argument naming the option (--time-weight / time_weight) for a
// bad value, or when the options are given to a policy that does not read them.
void check_planner_options(std::string_view policy, const PlannerOptions& options);

// `options` with the planner options set in (what make_policy gets).
LearnerOptions with_planner_options(LearnerOptions options, const PlannerOptions& planner);

// "time_weight=100,plan_budget=8": the options that differ from the policy's
// defaults, in that order; empty when all are defaults or the policy reads none.
std::string planner_options_label(std::string_view policy, const PlannerOptions& options);

// "eco(time_weight=100)", or the policy alone when the label is empty.
std::string policy_label(std::string_view policy, const PlannerOptions& options);

// run_params of a run of a policy that reads planner options: time_weight and
// plan_budget as the run used them (defaults filled in), and policy_options
// when planner_options_label is not empty. Nothing for other policies.
KeyValues planner_option_params(std::string_view policy, const PlannerOptions& options);

}  // namespace agvsim
