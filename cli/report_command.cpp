// `agvsim report`: the comparison tables of a results store (the views of
// docs/sql.md) on the terminal, and with --out as files beside the figures.
#include "atomic_write.hpp"
#include "command.hpp"

#include "agvsim/io/result_store.hpp"
#include "agvsim/reports/comparison_figure.hpp"
#include "agvsim/reports/comparison_report.hpp"
#include "agvsim/reports/figures.hpp"
#include "agvsim/reports/report_filter.hpp"
#include "agvsim/reports/table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace agvsim::cli {
namespace {

struct ReportArguments {
  std::string db;
  ReportFilter filter;
  std::string format = "table";
  std::string out;
  std::vector<std::string> sections;  // --section: only these tables, in report order; empty: all
  std::vector<std::string> columns;   // --columns: only these columns of each table shown; empty: all
  FigureOptions figures;
};

struct ReportSection {
  std::string name;  // file stem of its CSV
  Table table;
};

std::vector<ReportSection> report_sections(const ResultStore& store, const ReportFilter& filter,
                                           const std::vector<std::string>& only) {
  std::vector<ReportSection> all{{"policy_comparison", policy_comparison_table(store, filter)},
                                 {"paired_comparison", paired_comparison_table(store, filter)},
                                 {"shift_kpis", shift_kpis_table(store, filter)},
                                 {"training_runs", training_summary_table(store, filter)}};
  std::vector<ReportSection> shown;
  for (ReportSection& section : all) {
    const bool asked = only.empty() || std::find(only.begin(), only.end(), section.name) != only.end();
    if (asked && !section.table.rows.empty()) shown.push_back(std::move(section));
  }
  return shown;
}

std::string render(const Table& table, const std::string& format) {
  if (format == "markdown") return render_markdown(table);
  if (format == "csv") return render_csv(table);
  return render_text(table);
}

std::string selection_text(const ReportFilter& filter) {
  std::string text;
  if (!filter.policies.empty()) text += fmt::format("policies {}", fmt::join(filter.policies, ", "));
  if (!filter.runs.empty()) text += fmt::format("{}runs {}", text.empty() ? "" : "; ", fmt::join(filter.runs, ", "));
  if (!filter.scenarios.empty()) {
    text += fmt::format("{}scenarios {}", text.empty() ? "" : "; ", fmt::join(filter.scenarios, ", "));
  }
  if (!filter.layouts.empty()) {
    text += fmt::format("{}layouts {}", text.empty() ? "" : "; ", fmt::join(filter.layouts, ", "));
  }
  return text.empty() ? "every run" : text;
}

// The whole report in one document (table and markdown formats). With
// --section just the tables asked for, ready to paste (e.g. into a README).
std::string report_document(const std::vector<ReportSection>& sections, const ReportArguments& args) {
  std::string text = !args.sections.empty()    ? std::string()
                     : args.format == "markdown"
                         ? fmt::format("# agvsim report\n\nStore {}, {}.\n\n", markdown_text(args.db),
                                       markdown_text(selection_text(args.filter)))
                         : fmt::format("agvsim report of {} ({})\n\n", visible_text(args.db),
                                       visible_text(selection_text(args.filter)));
  for (const ReportSection& section : sections) text += render(section.table, args.format) + "\n";
  return text;
}

// Writes the tables and the figures into args.out; returns the files written.
std::vector<std::string> write_report_files(const ResultStore& store, const std::vector<ReportSection>& sections,
                                            const ReportArguments& args) {
  const std::filesystem::path out(args.out);
  std::filesystem::create_directories(out);
  std::vector<std::string> written;
  if (args.format == "csv") {
    for (const ReportSection& section : sections) {
      const auto file = out / (section.name + ".csv");
      write_file_atomically(file, render_csv(section.table));
      written.push_back(file.string());
    }
  } else {
    const auto file = out / (args.format == "markdown" ? "report.md" : "report.txt");
    write_file_atomically(file, report_document(sections, args));
    written.push_back(file.string());
  }
  for (std::string& figure : write_report_figures(store, args.filter, args.out, args.figures)) {
    written.push_back(std::move(figure));
  }
  for (std::string& figure : write_comparison_figures(store, args.filter, args.out)) written.push_back(std::move(figure));
  return written;
}

int run_report(const ReportArguments& args) {
  // ResultStore creates a missing file; a report must not leave an empty store behind.
  std::error_code error;
  if (!std::filesystem::is_regular_file(args.db, error)) {
    fmt::print(stderr, "agvsim: error: {}: no such results store\n", args.db);
    return kExitInvalidInput;
  }
  if (std::filesystem::file_size(args.db, error) == 0) {
    fmt::print(stderr, "agvsim: error: {}: not an agvsim results store (the file is empty)\n", args.db);
    return kExitInvalidInput;
  }
  // Read-only: a report or replay of a store in a read-only folder must work.
  const ResultStore store(args.db, StoreAccess::read_only);
  std::vector<ReportSection> sections = report_sections(store, args.filter, args.sections);
  if (!args.columns.empty()) {
    try {
      for (ReportSection& section : sections) section.table = select_columns(section.table, args.columns);
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "agvsim: --columns: {}\n", e.what());
      return kExitUsage;
    }
  }
  if (sections.empty()) {
    if (args.sections.empty()) {
      fmt::print("no runs and no training runs in {} match the selection ({})\n", visible_text(args.db),
                 visible_text(selection_text(args.filter)));
    } else {
      fmt::print("no rows in {} for {} with the selection ({})\n", visible_text(args.db),
                 fmt::join(args.sections, ", "), visible_text(selection_text(args.filter)));
    }
    return kExitOk;
  }
  if (args.format == "csv") {
    for (const ReportSection& section : sections) fmt::print("{}\n{}\n", section.table.title, render_csv(section.table));
  } else {
    fmt::print("{}", report_document(sections, args));
  }
  if (!args.out.empty()) {
    for (const std::string& file : write_report_files(store, sections, args)) fmt::print("wrote {}\n", file);
  }
  return kExitOk;
}

}  // namespace

void add_report_command(CLI::App& app, CommandActions& actions) {
  auto args = std::make_shared<ReportArguments>();
  CLI::App* cmd = app.add_subcommand("report", "Compare policies, seeds, shifts and training runs of a results store");
  cmd->add_option("--db", args->db, "SQLite results store (written by simulate, train or experiment)")->required();
  cmd->add_option("--policy", args->filter.policies, "Only runs of this policy (repeat for several)");
  cmd->add_option("--run", args->filter.runs, "Only this run_id (repeat for several)");
  cmd->add_option("--scenario", args->filter.scenarios,
                  "Only runs of this scenario: its name (runs.scenario) or fingerprint (the 8 digits the "
                  "report shows after the name); repeat for several");
  cmd->add_option("--layout", args->filter.layouts,
                  "Only runs on this layout: as the runs were given it (runs.layout) or its last path parts "
                  "(paper, data/paper); repeat for several");
  cmd->add_option("--format", args->format, "Output format")
      ->check(CLI::IsMember({"table", "markdown", "csv"}))
      ->capture_default_str();
  cmd->add_option("--out", args->out,
                  "Folder for the files: report.txt (table), report.md (markdown) or one .csv per table, "
                  "and the figures");
  cmd->add_flag("--run-figures", args->figures.run_figures,
                "With --out, also the figures of single runs (route maps, congestion maps, Gantt charts of the "
                "AGVs' states, shift charts), named by run, policy and scenario; --run draws them for its runs");
  cmd->add_option("--section", args->sections,
                  "Only this table (repeat for several; shown in report order): policy_comparison, "
                  "paired_comparison, shift_kpis, training_runs")
      ->check(CLI::IsMember({"policy_comparison", "paired_comparison", "shift_kpis", "training_runs"}));
  cmd->add_option("--columns", args->columns,
                  "Only these columns, in this order, of every table shown (comma-separated header names, e.g. "
                  "policy,runs,energy_kj,energy_ci95_kj; with --section for one table)")
      ->delimiter(',');
  cmd->footer("Exit codes: 0 done (also for an empty selection), 1 missing or unreadable store, 2 usage.");
  actions.push_back({cmd, [args] { return run_report(*args); }});
}

}  // namespace agvsim::cli
