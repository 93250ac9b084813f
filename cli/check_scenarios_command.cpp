// `agvsim check-scenarios DIR [--policy P ...] [--scenario NAME ...] [--list]`:
// runs every conflict scenario under DIR (agvsim/io/scenario_io.hpp) with
// every policy its expect.csv names, and prints one table row per run.
#include "command.hpp"
#include "scenario_check.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/scenario_io.hpp"
#include "agvsim/policies/registry.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace agvsim::cli {
namespace {

struct CheckScenariosArguments {
  std::string dir;
  std::vector<std::string> policies;   // empty: every policy expect.csv names
  std::vector<std::string> scenarios;  // empty: every scenario folder
  bool list = false;
  ScenarioCheckOptions run;
};

std::vector<std::string> policy_names() {
  std::vector<std::string> names;
  for (const auto& p : list_policies()) names.emplace_back(p.name);
  return names;
}

bool wanted(const std::vector<std::string>& filter, const std::string& name) {
  return filter.empty() || std::find(filter.begin(), filter.end(), name) != filter.end();
}

std::string folder_name(const std::string& folder) {
  const std::filesystem::path p(folder);
  return (p.filename().empty() ? p.parent_path() : p).filename().string();
}

// One line on stderr, rewritten in place, when stderr is a terminal.
class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), shown_(::isatty(::fileno(stderr)) == 1 && total > 1) {}
  void show(std::size_t done, const std::string& what) {
    if (!shown_) return;
    fmt::print(stderr, "\r\033[K[{}/{}] {}", done, total_, what);
    std::fflush(stderr);
  }
  void finish() {
    if (shown_) fmt::print(stderr, "\r\033[K");
  }

 private:
  std::size_t total_;
  bool shown_;
};

std::string checker_text(const ScenarioCheck& c) {
  if (!c.checked) return "-";
  return c.collisions == 0 ? "ok" : fmt::format("{} violations", c.collisions);
}

void print_table(const std::vector<ScenarioCheck>& rows) {
  constexpr std::size_t kColumns = 8;
  using Cells = std::array<std::string, kColumns>;
  std::vector<Cells> cells{{"scenario", "policy", "tasks", "status", "conflicts", "deadlocks", "checker", "result"}};
  for (const auto& r : rows) {
    cells.push_back({r.scenario, r.policy, fmt::format("{}/{}", r.tasks_done, r.tasks_total), r.status,
                     fmt::format("{}", r.conflicts), fmt::format("{}", r.deadlocks), checker_text(r),
                     r.passed() ? std::string("PASS") : "FAIL: " + r.reason()});
  }
  std::array<std::size_t, kColumns> width{};
  for (const auto& row : cells) {
    for (std::size_t k = 0; k < kColumns; ++k) width[k] = std::max(width[k], row[k].size());
  }
  for (const auto& row : cells) {
    std::string line;
    for (std::size_t k = 0; k + 1 < kColumns; ++k) line += fmt::format("{:<{}}  ", row[k], width[k]);
    fmt::print("{}{}\n", line, row[kColumns - 1]);
  }
}

void print_failure_details(const std::vector<ScenarioCheck>& rows) {
  bool header = false;
  for (const auto& r : rows) {
    if (r.passed() || r.reproduce.empty()) continue;
    if (!header) fmt::print("\nfailed runs:\n");
    header = true;
    fmt::print("  {} / {}: {}\n", r.scenario, r.policy, r.reason());
    if (!r.ending.empty()) fmt::print("    ended: {}\n", r.ending);
    fmt::print("    rerun: {}\n", r.reproduce);
  }
}

int run_list(const std::vector<std::string>& folders) {
  for (const auto& folder : folders) {
    const ConflictScenario s = load_conflict_scenario(folder, policy_names());
    std::string policies;
    for (const auto& e : s.expectations) policies += (policies.empty() ? "" : ",") + e.policy;
    fmt::print("{:<28} {} ({} AGVs, {} tasks; {})\n", s.name, s.description,
               s.settings.agvs ? *s.settings.agvs : fleet_size_for(s.tasks), s.tasks.size(), policies);
  }
  return kExitOk;
}

int run_check_scenarios(const CheckScenariosArguments& args) {
  std::vector<std::string> folders = find_conflict_scenarios(args.dir);
  for (const auto& name : args.scenarios) {
    if (std::none_of(folders.begin(), folders.end(), [&](const auto& f) { return folder_name(f) == name; })) {
      fmt::print(stderr, "agvsim: no scenario '{}' in {}\n", name, args.dir);
      return kExitInvalidInput;
    }
  }
  std::erase_if(folders, [&](const auto& f) { return !wanted(args.scenarios, folder_name(f)); });
  if (args.list) return run_list(folders);

  std::vector<ScenarioCheck> rows;
  std::vector<std::unique_ptr<ConflictScenario>> scenarios;
  std::vector<std::pair<const ConflictScenario*, const ScenarioExpectation*>> runs;
  for (const auto& folder : folders) {
    try {
      scenarios.push_back(std::make_unique<ConflictScenario>(load_conflict_scenario(folder, policy_names())));
    } catch (const InputError& e) {
      for (const auto& d : e.diagnostics()) fmt::print(stderr, "{}\n", format_diagnostic(d));
      ScenarioCheck bad;
      bad.scenario = folder_name(folder);
      bad.policy = "-";
      bad.status = "bad input";
      bad.failures.push_back(fmt::format("{} problem{} in the scenario's files (on stderr)", e.diagnostics().size(),
                                         e.diagnostics().size() == 1 ? "" : "s"));
      rows.push_back(std::move(bad));
      continue;
    }
    for (const auto& e : scenarios.back()->expectations) {
      if (wanted(args.policies, e.policy)) runs.emplace_back(scenarios.back().get(), &e);
    }
  }
  if (runs.empty() && rows.empty()) {
    fmt::print(stderr, "agvsim: no expect.csv row in {} names the policies asked for\n", args.dir);
    return kExitInvalidInput;
  }
  Progress progress(runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    progress.show(k + 1, fmt::format("{} / {}", runs[k].first->name, runs[k].second->policy));
    rows.push_back(check_scenario(*runs[k].first, *runs[k].second, args.run));
  }
  progress.finish();
  print_table(rows);
  print_failure_details(rows);
  const auto passed = static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [](const auto& r) {
    return r.passed();
  }));
  fmt::print("\n{} of {} checks passed, {} failed ({} scenario{})\n", passed, rows.size(), rows.size() - passed,
             folders.size(), folders.size() == 1 ? "" : "s");
  return passed == rows.size() ? kExitOk : kExitInvalidInput;
}

}  // namespace

void add_check_scenarios_command(CLI::App& app, CommandActions& actions) {
  auto args = std::make_shared<CheckScenariosArguments>();
  CLI::App* c = app.add_subcommand(
      "check-scenarios", "Run the conflict scenarios under DIR with the policies their expect.csv names");
  c->add_option("DIR", args->dir, "A folder of scenario folders (e.g. data/scenarios), or one scenario folder")
      ->required();
  c->add_option("--policy", args->policies, "Only the expect.csv rows of these policies (repeatable)")
      ->check(CLI::IsMember(policy_names()));
  c->add_option("--scenario", args->scenarios, "Only the scenario folder of this name (repeatable)");
  c->add_flag("--list", args->list, "List the scenarios with their descriptions; run nothing");
  c->add_option("--max-wall-time", args->run.max_wall_time_s, "Wall-time limit of each run, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->footer("A scenario folder holds a layout (nodes.csv, edges.csv, ...), tasks.csv, expect.csv "
            "(policy,tasks_done,status,max_conflicts,max_deadlocks,checker) and optionally settings.csv "
            "(option,value) and README.md; see docs/engine.md, \"Conflict scenarios\".\n"
            "Exit codes: 0 every check passed, 1 a check failed or bad input, 2 usage.");
  actions.push_back({c, [args] { return run_check_scenarios(*args); }});
}

}  // namespace agvsim::cli
