// One conflict scenario x one policy: set the run up as `agvsim simulate
// --tasks` would with the scenario's settings, run it with the trace
// recorded, validate the trace, compare with the expect.csv row.
#include "scenario_check.hpp"

#include "shift_options.hpp"

#include "agvsim/runner/shift_settings.hpp"

#include "agvsim/core/dispatch.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/core/trace.hpp"
#include "agvsim/core/trace_check.hpp"
#include "agvsim/policies/registry.hpp"

#include <fmt/format.h>

#include <exception>
#include <filesystem>
#include <memory>

namespace agvsim::cli {
namespace {

constexpr double kJoulesPerKwh = 3.6e6;
constexpr double kWattsPerKw = 1e3;

ShiftSpec shift_options_for(const ScenarioSettings& s) {
  ShiftSpec o;
  if (s.agvs) o.agvs = *s.agvs;
  if (s.dispatch) o.dispatch = *s.dispatch;
  if (s.idle) o.idle = std::string(to_string(*s.idle));
  if (s.battery_kwh) o.battery.capacity_j = *s.battery_kwh * kJoulesPerKwh;
  if (s.initial_soc) o.battery.initial_soc = *s.initial_soc;
  if (s.low_soc) o.battery.low_soc = *s.low_soc;
  if (s.target_soc) o.battery.target_soc = *s.target_soc;
  if (s.charge_kw) o.battery.charge_power_w = *s.charge_kw * kWattsPerKw;
  return o;
}

std::string agv_list(const std::vector<std::size_t>& agvs) {
  std::string out;
  for (std::size_t a : agvs) out += fmt::format("{}{}", out.empty() ? "" : ",", a + 1);
  return out;
}

std::string node_name(const Layout& layout, NodeIndex node) {
  return node == kNoNode ? std::string("?") : layout.node(node).id;
}

// How a run that did not complete ended, in the engine's own words: its last
// gridlock, the deadlocks nobody backed out of, flat batteries, and the tasks
// left open with the AGV each was given to.
std::string describe_ending(const Layout& layout, const std::vector<Task>& tasks, const RunResult& r) {
  std::vector<std::string> parts;
  if (!r.gridlocks.empty()) {
    const GridlockRecord& g = r.gridlocks.back();
    parts.push_back(fmt::format("gridlock at {:.1f} s (no progress since {:.1f} s), AGVs {}", g.time_s, g.since_s,
                                agv_list(g.agvs)));
  }
  for (const auto& d : r.deadlocks) {
    if (d.resolved_s) continue;
    parts.push_back(fmt::format("deadlock at {:.1f} s, AGVs {} at {}: {}", d.time_s, agv_list(d.agvs),
                                node_name(layout, d.node), d.resolution.empty() ? "-" : d.resolution));
  }
  for (const auto& f : r.flat_batteries) {
    parts.push_back(fmt::format("AGV {} flat at {} at {:.1f} s", f.agv + 1, node_name(layout, f.node), f.time_s));
  }
  std::string open;
  for (const auto& t : r.tasks) {
    if (t.complete_s || t.task >= tasks.size()) continue;
    open += fmt::format("{}{}{}", open.empty() ? "" : ", ", tasks[t.task].id,
                        t.agv ? fmt::format(" (AGV {})", *t.agv + 1) : std::string(" (not started)"));
  }
  if (!open.empty()) parts.push_back("open tasks " + open);
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

// Keeps the trace for the checker, up to a bound: a small scenario's run has
// thousands of events, and one that spins in place until its wall-time limit
// would otherwise hold gigabytes of them.
class BoundedTrace final : public SimulationObserver {
 public:
  explicit BoundedTrace(std::size_t limit) : limit_(limit) {}
  void on_trace(const TraceEvent& e) override {
    if (events.size() < limit_) {
      events.push_back(e);
    } else {
      overflowed = true;
    }
  }
  std::vector<TraceEvent> events;
  bool overflowed = false;

 private:
  std::size_t limit_;
};

std::unique_ptr<RoutingPolicy> policy_for(const std::string& name, const Layout& layout, std::uint64_t seed) {
  if (!is_learning_policy(name)) return make_policy(name, layout, seed);
  auto learner = make_learning_policy(name, layout, seed);
  learner->set_training(false);
  return learner;
}

void compare(const ScenarioExpectation& e, ScenarioCheck& c) {
  if (to_string(e.status) != c.status) {
    c.failures.push_back(fmt::format("status {}, expected {}", c.status, to_string(e.status)));
  }
  const std::size_t wanted = e.tasks_done.value_or(c.tasks_total);
  if (c.tasks_done < wanted) {
    c.failures.push_back(fmt::format("{}/{} tasks done, expected {}", c.tasks_done, c.tasks_total,
                                     e.tasks_done ? fmt::format("at least {}", wanted) : std::string("all")));
  }
  if (e.max_conflicts && c.conflicts > *e.max_conflicts) {
    c.failures.push_back(fmt::format("{} conflicts, at most {} expected", c.conflicts, *e.max_conflicts));
  }
  if (e.max_deadlocks && c.deadlocks > *e.max_deadlocks) {
    c.failures.push_back(fmt::format("{} deadlocks, at most {} expected", c.deadlocks, *e.max_deadlocks));
  }
}

}  // namespace

std::string ScenarioCheck::reason() const {
  std::string out;
  for (const auto& f : failures) out += (out.empty() ? "" : "; ") + f;
  return out;
}

std::string simulate_command_for(const ConflictScenario& scenario, const std::string& policy) {
  const ScenarioSettings& s = scenario.settings;
  const std::string tasks = (std::filesystem::path(scenario.folder) / "tasks.csv").string();
  std::string cmd = fmt::format("agvsim simulate --layout {} --tasks {} --policy {} --max-sim-time {:g}",
                                scenario.folder, tasks, policy, s.max_sim_time_s.value_or(kDefaultScenarioSimTimeS));
  if (s.agvs) cmd += fmt::format(" --agvs {}", *s.agvs);
  if (s.dispatch) cmd += fmt::format(" --dispatch {}", *s.dispatch);
  if (s.idle) cmd += fmt::format(" --idle {}", to_string(*s.idle));
  if (s.battery_kwh) cmd += fmt::format(" --battery-kwh {:g}", *s.battery_kwh);
  if (s.initial_soc) cmd += fmt::format(" --initial-soc {:g}", *s.initial_soc);
  if (s.low_soc) cmd += fmt::format(" --low-soc {:g}", *s.low_soc);
  if (s.target_soc) cmd += fmt::format(" --target-soc {:g}", *s.target_soc);
  if (s.charge_kw) cmd += fmt::format(" --charge-kw {:g}", *s.charge_kw);
  if (s.energy) cmd += fmt::format(" --energy {}", to_string(*s.energy));
  if (s.seed) cmd += fmt::format(" --seed {}", *s.seed);
  return cmd;
}

ScenarioCheck check_scenario(const ConflictScenario& scenario, const ScenarioExpectation& expected,
                             const ScenarioCheckOptions& options) {
  ScenarioCheck c;
  c.scenario = scenario.name;
  c.policy = expected.policy;
  c.tasks_total = scenario.tasks.size();
  c.reproduce = simulate_command_for(scenario, expected.policy);
  const ScenarioSettings& s = scenario.settings;
  try {
    SimulationConfig config;
    apply_shift_spec(shift_options_for(s), false, scenario.folder, scenario.layout, scenario.tasks, config);
    config.seed = s.seed.value_or(config.seed);
    config.max_sim_time_s = s.max_sim_time_s.value_or(kDefaultScenarioSimTimeS);
    config.max_wall_time_s = options.max_wall_time_s;
    if (s.energy) config.energy.preset = *s.energy;
    auto policy = policy_for(expected.policy, scenario.layout, config.seed);
    Simulation sim(scenario.layout, scenario.tasks, config, *policy, nullptr,
                   make_dispatcher(s.dispatch.value_or("fixed")));
    BoundedTrace trace(options.max_trace_events);
    sim.add_observer(trace);
    const RunResult result = sim.run();
    c.status = std::string(to_string(result.status));
    c.tasks_done = result.tasks_completed;
    c.conflicts = result.conflict_count();
    c.deadlocks = result.deadlocks.size();
    c.checked = !trace.overflowed;
    const auto violations = c.checked ? validate(scenario.layout, trace.events) : std::vector<TraceViolation>{};
    c.collisions = violations.size();
    compare(expected, c);
    if (expected.checker_must_pass && !c.checked) {
      c.failures.push_back(fmt::format("checker: not run, the trace has more than {} events", options.max_trace_events));
    }
    if (expected.checker_must_pass && !violations.empty()) {
      c.failures.push_back(fmt::format("checker: {} violation{} (first at {:.1f} s: {})", violations.size(),
                                       violations.size() == 1 ? "" : "s", violations.front().time_s,
                                       violations.front().what));
    }
    if (result.status != RunStatus::completed) c.ending = describe_ending(scenario.layout, scenario.tasks, result);
  } catch (const std::exception& e) {
    c.status = "not run";
    c.failures.push_back(fmt::format("cannot start: {}", e.what()));
  }
  return c;
}

}  // namespace agvsim::cli
