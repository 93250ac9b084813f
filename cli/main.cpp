// agvsim: command-line entry point. Parses, dispatches to the chosen
// subcommand, and turns errors into messages and exit codes (command.hpp).
#include "command.hpp"
#include "number_checks.hpp"

#include "agvsim/io/input_error.hpp"

#include <fmt/format.h>

#include <csignal>
#include <exception>

namespace {

int run_reporting_errors(const std::function<int()>& run) {
  try {
    return run();
  } catch (const agvsim::InputError& e) {
    for (const auto& d : e.diagnostics()) fmt::print(stderr, "{}\n", agvsim::format_diagnostic(d));
    if (e.diagnostics().empty()) fmt::print(stderr, "agvsim: {}\n", e.what());
    return agvsim::cli::kExitInvalidInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "agvsim: error: {}\n", e.what());
    return agvsim::cli::kExitInvalidInput;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f) the kernel's default kills the process
  // with SIGXFSZ before any message; ignored, the write fails with EFBIG and
  // the store's or the output's error path names the file (issue 18).
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"agvsim: discrete-event simulator of AGV fleets in warehouses", "agvsim"};
  app.set_version_flag("--version", std::string("agvsim ") + AGVSIM_VERSION);
  app.require_subcommand(1);
  app.footer(fmt::format("Shipped layouts: {} (the paper's warehouse: {}/paper)",
                         AGVSIM_DEFAULT_DATA_DIR, AGVSIM_DEFAULT_DATA_DIR));

  agvsim::cli::CommandActions actions;
  agvsim::cli::add_layout_commands(app, actions);
  agvsim::cli::add_simulate_commands(app, actions);
  agvsim::cli::add_train_command(app, actions);
  agvsim::cli::add_experiment_command(app, actions);
  agvsim::cli::add_orders_commands(app, actions);
  agvsim::cli::add_report_command(app, actions);
  agvsim::cli::add_replay_command(app, actions);
  agvsim::cli::add_sweep_commands(app, actions);
  agvsim::cli::add_check_scenarios_command(app, actions);
  agvsim::cli::check_every_number(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, version or the usage error
    return code == 0 ? agvsim::cli::kExitOk : agvsim::cli::kExitUsage;
  }
  for (const auto& action : actions) {
    if (action.command->parsed()) return run_reporting_errors(action.run);
  }
  fmt::print(stderr, "agvsim: no command given; see agvsim --help\n");
  return agvsim::cli::kExitUsage;
}
