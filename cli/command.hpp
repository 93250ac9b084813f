// How subcommands plug into the agvsim program: each registers its options on
// the parser and leaves behind what to run when the user picked it, so main()
// stays a dispatcher and a new subcommand is one new file plus one call.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <vector>

namespace agvsim::cli {

// Process exit codes, the same for every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalidInput = 1;  // bad files, failed checks, write errors
inline constexpr int kExitUsage = 2;         // wrong command line
inline constexpr int kExitRunIncomplete = 3;  // simulate: the run ended without finishing every task
// simulate: the progress watchdog found the fleet gridlocked and it was never
// freed (RunStatus::gridlock); apart from 3 so scripts can tell a stuck
// fleet from a run that merely ran out of time.
inline constexpr int kExitGridlock = 4;

struct CommandAction {
  const CLI::App* command = nullptr;  // owned by the parent CLI::App
  std::function<int()> run;           // returns the exit code
};
using CommandActions = std::vector<CommandAction>;

// `agvsim layout validate|render` (layout_command.cpp).
void add_layout_commands(CLI::App& app, CommandActions& actions);
// `agvsim simulate` and `agvsim policies` (simulate_command.cpp).
void add_simulate_commands(CLI::App& app, CommandActions& actions);
// `agvsim train` (train_command.cpp).
void add_train_command(CLI::App& app, CommandActions& actions);
// `agvsim experiment` (experiment_command.cpp).
void add_experiment_command(CLI::App& app, CommandActions& actions);
// `agvsim orders generate` (orders_command.cpp).
void add_orders_commands(CLI::App& app, CommandActions& actions);
// `agvsim report` (report_command.cpp).
void add_report_command(CLI::App& app, CommandActions& actions);
// `agvsim replay` (replay_command.cpp).
void add_replay_command(CLI::App& app, CommandActions& actions);
// `agvsim sweep` and `agvsim merge` (sweep_command.cpp).
void add_sweep_commands(CLI::App& app, CommandActions& actions);
// `agvsim check-scenarios` (check_scenarios_command.cpp).
void add_check_scenarios_command(CLI::App& app, CommandActions& actions);

}  // namespace agvsim::cli
