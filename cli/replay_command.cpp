// `agvsim replay --db FILE --run ID -o run.html [--layout PATH]`: one stored
// run (stored with --trace) as a self-contained HTML page that animates it.
#include "atomic_write.hpp"
#include "command.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/replay_page.hpp"
#include "agvsim/reports/replay_run.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace agvsim::cli {
namespace {

struct ReplayArguments {
  std::string db;
  std::int64_t run_id = 0;
  std::string output_path;
  std::string layout;  // empty: the run's own runs.layout
};

Layout load_run_layout(const std::string& path, bool given, std::int64_t run_id) {
  try {
    return load_layout(path);
  } catch (const InputError&) {
    // The stored path is as simulate was given it, so it may be relative to
    // another working directory: say how to point at the layout instead.
    if (!given) {
      fmt::print(stderr, "agvsim: run {} was stored with layout '{}', which does not load from here; "
                         "pass it with --layout PATH\n", run_id, path);
    }
    throw;
  }
}

int run_replay(const ReplayArguments& args) {
  // ResultStore creates missing files; a replay must not leave an empty store behind.
  if (!std::filesystem::is_regular_file(args.db)) {
    fmt::print(stderr, "agvsim: {}: no such results store\n", args.db);
    return kExitInvalidInput;
  }
  // Read-only: a report or replay of a store in a read-only folder must work.
  const ResultStore store(args.db, StoreAccess::read_only);
  const ReplayRun run = read_replay_run(store, args.run_id);
  const bool layout_given = !args.layout.empty();
  const Layout layout = load_run_layout(layout_given ? args.layout : run.layout, layout_given, args.run_id);
  write_file_atomically(args.output_path, render_replay_page(run, layout));
  fmt::print(status_stream_for(args.output_path), "wrote {}: run {} ({}, {} AGVs, {} events, {:.1f} s)\n",
             args.output_path, run.run_id, run.policy, run.agvs.size(), run.events.size(), run.end_s);
  return kExitOk;
}

}  // namespace

void add_replay_command(CLI::App& app, CommandActions& actions) {
  auto args = std::make_shared<ReplayArguments>();
  CLI::App* replay = app.add_subcommand("replay", "Write a stored run (simulated with --trace) as an animated HTML page");
  replay->add_option("--db", args->db, "SQLite results store")->required();
  replay->add_option("--run", args->run_id, "run_id of the run to replay")->required();
  replay->add_option("-o,--output", args->output_path, "HTML file to write")->required();
  replay->add_option("--layout", args->layout, "Layout folder or .map (default: the run's stored layout path)");
  replay->footer("Open the page in a browser; append #autoplay to its URL to play at once at 100x.");
  actions.push_back({replay, [args] { return run_replay(*args); }});
}

}  // namespace agvsim::cli
