// `agvsim simulate`: one run of a policy on a layout and its tasks, summarised
// on the terminal and written to SQLite; `agvsim policies` lists the policies.
#include "command.hpp"
#include "learner_training.hpp"
#include "shift_options.hpp"

#include "agvsim/core/gridlock_time.hpp"
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/shift_kpis.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/core/trace_check.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/runner/run_pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>

namespace agvsim::cli {
namespace {

struct SimulateArguments {
  RunSpec spec = default_run_spec();
  std::string db;
};

void print_shift_summary(const RunResult& r, const std::vector<Task>& tasks) {
  std::vector<std::optional<double>> due;
  for (const Task& t : tasks) due.push_back(t.due_s);
  const ShiftKpis k = shift_kpis(r, due);
  fmt::print("orders           {} done, {} refused, {} open of {} ({} late)\n", k.completed, k.refused,
             k.open, k.orders, k.late);
  fmt::print("throughput       {:.1f} orders/hour over {:.2f} h\n", k.orders_per_hour, k.hours);
  if (k.lead_p50_s) {
    fmt::print("lead time        p50 {:.0f} s, p90 {:.0f} s, p95 {:.0f} s, max {:.0f} s\n", *k.lead_p50_s,
               *k.lead_p90_s, *k.lead_p95_s, *k.lead_max_s);
  }
  if (k.energy_per_order_j) {
    fmt::print("energy           {:.1f} kJ per order, {:.1f} kJ per hour\n", *k.energy_per_order_j / 1e3,
               k.energy_per_hour_j / 1e3);
  }
  std::string use;
  for (int s = 0; s < kAgvStateCount; ++s) {
    if (k.utilisation[static_cast<std::size_t>(s)] < 0.0005) continue;
    use += fmt::format("{}{} {:.1f}%", use.empty() ? "" : ", ", to_string(static_cast<AgvState>(s)),
                       100.0 * k.utilisation[static_cast<std::size_t>(s)]);
  }
  fmt::print("AGV time         {}\n", use);
  fmt::print("charging         {} charges, longest charger queue {}; {} flat batteries; {} breakdowns\n",
             r.charges.size(), k.max_charger_queue, k.flat_batteries, k.breakdowns);
  // A fleet that mostly stands in queues still makes progress, so the
  // watchdog stays quiet; the figures above would be read as the layout's
  // capacity, which they are not (it serves more with fewer AGVs or orders).
  constexpr double kCongestedBlockedShare = 0.5;
  const double blocked = k.utilisation[static_cast<std::size_t>(AgvState::blocked)];
  if (blocked > kCongestedBlockedShare) {
    fmt::print(stderr,
               "agvsim: warning: congested: the AGVs stood blocked {:.1f}% of the shift and served {} of {} "
               "orders; the layout carries more with fewer AGVs or a lower order rate (docs/shifts.md, "
               "\"Capacity\")\n",
               100.0 * blocked, k.completed, k.orders);
  }
}

// The energy against the bound that fits the run: a run cut short is held
// against the work it did, and never shows a ratio below 1.
std::string energy_against_bound(const RunResult& r, const LowerBoundComparison& bound) {
  if (!bound.ratio) {
    const char* why = bound.basis == BoundBasis::not_comparable ? "the run did not finish"
                      : bound.bound_j <= 0.0                     ? "no completed work to compare"
                                                                 : "the energy is below the bound";
    return fmt::format("not comparable with the lower bound: {}", why);
  }
  if (bound.basis == BoundBasis::every_task) {
    return fmt::format("{:.3f} x the lower bound of {:.1f} kJ", *bound.ratio, bound.bound_j / 1e3);
  }
  const auto loaded = std::count_if(r.tasks.begin(), r.tasks.end(),
                                    [](const TaskRecord& t) { return t.pickup_s && !t.complete_s; });
  return fmt::format("{:.3f} x the lower bound of the work done, {:.1f} kJ for {} completed and {} loaded tasks; "
                     "of every task {:.1f} kJ",
                     *bound.ratio, bound.bound_j / 1e3, r.tasks_completed, loaded, r.energy_lower_bound_j / 1e3);
}

// AGV numbers and node ids as users read them: "AGV 2 at R12, AGV 5 at B3".
std::string gridlocked_agvs(const GridlockRecord& g, const Layout& layout) {
  // A fleet-wide jam names hundreds of AGVs: the first few say where, the
  // store (gridlock_agvs) has them all.
  constexpr std::size_t kNamed = 12;
  std::string text;
  for (std::size_t k = 0; k < g.agvs.size() && k < kNamed; ++k) {
    const NodeIndex node = k < g.nodes.size() ? g.nodes[k] : kNoNode;
    text += fmt::format("{}AGV {} at {}", text.empty() ? "" : ", ", g.agvs[k] + 1,
                        node < layout.node_count() ? layout.node(node).id : std::string("?"));
  }
  if (g.agvs.size() > kNamed) {
    text += fmt::format(" and {} more AGVs (all in the gridlock_agvs table with --db)", g.agvs.size() - kNamed);
  }
  return text.empty() ? std::string("no AGV named") : text;
}

// One warning per episode on stderr, so a gridlock is never only a status word.
void warn_gridlocks(const RunResult& r, const Layout& layout) {
  for (std::size_t i = 0; i < r.gridlocks.size(); ++i) {
    const GridlockRecord& g = r.gridlocks[i];
    const std::string end = g.freed_s ? fmt::format("freed at {:.1f} s", *g.freed_s)
                                      : fmt::format("never freed: the run ended at {:.1f} s", r.end_s);
    fmt::print(stderr,
               "agvsim: warning: gridlock {} of {} at {:.1f} s: no task advanced since {:.1f} s; {}; {} orders "
               "affected; {} ({:.1f} s blocked)\n",
               i + 1, r.gridlocks.size(), g.time_s, g.since_s, gridlocked_agvs(g, layout), g.orders_affected, end,
               gridlock_blocked_s(g, r.end_s));
  }
}

void print_run_summary(const RunSpec& spec, const RunResult& r, std::size_t task_count,
                       const LowerBoundComparison& bound) {
  fmt::print("policy {} | dispatch {} | seed {} | energy model {}\n", policy_label(spec.policy, spec.planner),
             r.dispatcher, spec.seed, spec.energy);
  fmt::print("status           {}\n", to_string(r.status));
  fmt::print("tasks done       {} / {}\n", r.tasks_completed, task_count);
  fmt::print("makespan         {:.1f} s (last AGV parked at {:.1f} s)\n", r.makespan_s, r.end_s);
  fmt::print("total energy     {:.1f} kJ ({})\n", r.total_energy_j / 1e3, energy_against_bound(r, bound));
  if (bound.basis == BoundBasis::every_task && bound.ratio && r.energy_lower_bound_tight_j &&
      r.energy_lower_bound_capacity_j && *r.energy_lower_bound_capacity_j > 0.0) {
    // The tighter bounds of every task (docs/engine.md, "Energy lower bound").
    fmt::print("tighter bounds   {:.1f} kJ with turns ({:.3f} x), {:.1f} kJ with service capacity ({:.3f} x)\n",
               *r.energy_lower_bound_tight_j / 1e3, r.total_energy_j / *r.energy_lower_bound_tight_j,
               *r.energy_lower_bound_capacity_j / 1e3, r.total_energy_j / *r.energy_lower_bound_capacity_j);
  }
  fmt::print("conflicts        {} (vertex {}, head-on {}, following {})\n", r.conflict_count(),
             r.conflicts_by_kind[0], r.conflicts_by_kind[1], r.conflicts_by_kind[2]);
  fmt::print("deadlocks        {}\n", r.deadlocks.size());
  if (!r.gridlocks.empty() || r.status == RunStatus::gridlock) {
    const auto freed = std::count_if(r.gridlocks.begin(), r.gridlocks.end(),
                                     [](const GridlockRecord& g) { return g.freed_s.has_value(); });
    fmt::print("gridlocks        {} episodes ({} freed), {:.1f} s blocked\n", r.gridlocks.size(), freed,
               gridlock_blocked_s(r));
  }
  fmt::print("waiting          {:.1f} AGV-seconds\n", r.wait_s);
  fmt::print("events           {} in {:.1f} ms\n", r.events, r.wall_s * 1e3);
}

int run_simulate(SimulateArguments args) {
  settle_task_source(args.spec);
  const RunSpec& spec = args.spec;
  PreparedRun prepared;
  try {
    prepared = prepare(spec);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "agvsim: {}\n", e.what());
    return kExitUsage;
  }
  // Open the store before the run: a bad --db path fails first, not after.
  std::unique_ptr<ResultStore> store;
  if (!args.db.empty()) store = std::make_unique<ResultStore>(args.db);
  if (!spec.model.empty()) {
    fmt::print("model            {} (greedy)\n", spec.model);
  } else if (prepared.learner != nullptr) {
    fmt::print("note             {} is untrained (greedy: route-level learners then drive on the planner's "
               "prior, like shortest); train it with `agvsim train --save FILE` and pass --model FILE\n",
               spec.policy);
  }
  ProgressPrinter progress;
  const ExecutedRun run = execute(prepared, store.get(), {&progress});
  progress.finish();
  const RunResult& result = run.result;
  const RunScenario& scenario = *prepared.scenario;
  print_run_summary(spec, result, scenario.tasks.size(), run.bound);
  warn_gridlocks(result, scenario.layout);
  if (is_shift(spec) || !result.charges.empty() || result.orders_refused > 0) {
    print_shift_summary(result, scenario.tasks);
  }
  if (spec.check) {
    for (const auto& v : run.violations) fmt::print(stderr, "collision: {}\n", v.what);
    if (run.violations.empty()) fmt::print("checker          no collisions in {} trace events\n", run.checked_events);
  }
  if (run.run_id) fmt::print("stored           run {} in {}\n", *run.run_id, args.db);
  if (!run.violations.empty()) return kExitInvalidInput;
  if (result.status == RunStatus::gridlock) return kExitGridlock;
  return finished(run) ? kExitOk : kExitRunIncomplete;
}

}  // namespace

void add_simulate_commands(CLI::App& app, CommandActions& actions) {
  auto args = std::make_shared<SimulateArguments>();
  CLI::App* sim = app.add_subcommand("simulate", "Run one routing policy on a layout and its tasks");
  add_scenario_options(*sim, args->spec);
  sim->add_option("--policy", args->spec.policy, fmt::format("Routing policy: {}", policy_names_text()))
      ->check(CLI::IsMember(policy_names()))
      ->capture_default_str();
  sim->add_option("--seed", args->spec.seed, "Seed of every random stream of the run")
      ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{INT64_MAX}))  // SQLite integers are signed
      ->capture_default_str();
  add_planner_options(*sim, args->spec);
  sim->add_option("--db", args->db, "SQLite file to append the run to");
  sim->add_option("--scenario", args->spec.scenario,
                  "Name of the scenario in the store (default: the layout's and the task file's names, "
                  "e.g. paper/tasks); reports group runs by the scenario's fingerprint, whatever the name");
  sim->add_option("--model", args->spec.model, "Model file from `agvsim train`: evaluate the learner greedily");
  sim->add_flag("--trace", args->spec.store_trace, "Also store every event in the events table");
  sim->add_flag("!--no-check", args->spec.check, "Skip the independent collision checker");
  sim->add_option("--max-wall-time", args->spec.max_wall_time_s, "Wall-time limit, s")->capture_default_str();
  sim->footer("Exit codes: 0 all tasks done (or the shift ran to its end), 1 bad input or a collision, "
              "2 usage, 3 run incomplete, 4 gridlock (the fleet stood still with work pending and was not "
              "freed; a warning names the AGVs and their nodes).");
  actions.push_back({sim, [args] { return run_simulate(*args); }});

  CLI::App* list = app.add_subcommand("policies", "List the routing policies");
  actions.push_back({list, [] {
                       for (const auto& p : list_policies()) {
                         fmt::print("{:<14} {}{}\n", p.name, p.summary, p.learns ? " (learns)" : "");
                       }
                       return kExitOk;
                     }});
}

}  // namespace agvsim::cli
