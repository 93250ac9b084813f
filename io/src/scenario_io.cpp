// Reading a conflict-scenario folder (scenario_io.hpp): the layout and tasks
// with their own readers, expect.csv and settings.csv on top of CsvTable, all
// problems of all files reported together as file:line.
#include "agvsim/io/scenario_io.hpp"

#include "agvsim/core/dispatch.hpp"
#include "agvsim/io/csv.hpp"
#include "agvsim/io/csv_table.hpp"
#include "agvsim/io/input_error.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <unordered_map>
#include <utility>

namespace agvsim {
namespace {

namespace fs = std::filesystem;

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<std::string> run_status_names() {
  std::vector<std::string> names;
  // RunStatus counts up from 0; to_string answers "?" past the last one.
  for (int k = 0; k < 256; ++k) {
    const auto name = to_string(static_cast<RunStatus>(k));
    if (name == "?") break;
    names.emplace_back(name);
  }
  return names;
}

std::optional<RunStatus> parse_run_status(std::string_view text) {
  for (int k = 0; k < 256; ++k) {
    const auto status = static_cast<RunStatus>(k);
    const auto name = to_string(status);
    if (name == "?") break;
    if (name == text) return status;
  }
  return std::nullopt;
}

// A whole number >= 0 in an optional column; empty: unset.
std::optional<std::size_t> cap(CsvRecord& record, const char* column) {
  const auto value = record.integer(column, Presence::optional);
  if (!value) return std::nullopt;
  if (*value < 0) {
    record.report(fmt::format("{} must not be negative, got {}", column, *value));
    return std::nullopt;
  }
  return static_cast<std::size_t>(*value);
}

std::vector<ScenarioExpectation> read_expectations(const std::string& path, std::span<const std::string> known,
                                                   std::size_t task_count, bool tasks_known,
                                                   DiagnosticSink& sink) {
  const CsvSchema schema{{"policy", "tasks_done", "status"}, {"max_conflicts", "max_deadlocks", "checker"}};
  auto table = read_csv_table(path, schema, sink);
  if (!table || !table->header_ok()) return {};
  if (table->size() == 0) {
    sink.add(path, table->header_line(), "no expectations: give one row per policy");
    return {};
  }
  std::vector<ScenarioExpectation> out;
  std::unordered_map<std::string, std::size_t> first_line;
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    ScenarioExpectation e;
    e.line = record.line();
    if (const auto policy = record.word("policy", Presence::required)) {
      e.policy = std::string(*policy);
      if (!known.empty() && std::find(known.begin(), known.end(), e.policy) == known.end()) {
        record.report(fmt::format("unknown policy '{}' (expected {})", e.policy,
                                  join({known.begin(), known.end()})));
      }
      const auto [it, inserted] = first_line.emplace(e.policy, e.line);
      if (!inserted) record.report(fmt::format("policy '{}' is listed twice (first on line {})", e.policy, it->second));
    }
    if (record.text("tasks_done") != "all") {
      if (const auto done = record.integer("tasks_done", Presence::required)) {
        if (*done < 0) {
          record.report(fmt::format("tasks_done must be 'all' or a whole number >= 0, got {}", *done));
        } else if (tasks_known && static_cast<std::size_t>(*done) > task_count) {
          record.report(fmt::format("tasks_done {} is more than the {} tasks in tasks.csv", *done, task_count));
        } else {
          e.tasks_done = static_cast<std::size_t>(*done);
        }
      }
    }
    if (const auto status = record.word("status", Presence::required)) {
      if (const auto parsed = parse_run_status(*status)) {
        e.status = *parsed;
      } else {
        record.report(fmt::format("unknown status '{}' (expected {})", *status, join(run_status_names())));
      }
    }
    e.max_conflicts = cap(record, "max_conflicts");
    e.max_deadlocks = cap(record, "max_deadlocks");
    if (const auto checker = record.word("checker", Presence::optional)) {
      if (*checker == "any") {
        e.checker_must_pass = false;
      } else if (*checker != "pass") {
        record.report(fmt::format("checker '{}' is neither 'pass' nor 'any'", *checker));
      }
    }
    if (record.ok()) out.push_back(std::move(e));
  }
  return out;
}

// Parses one settings.csv value into `s`; reports what is wrong with it.
using SettingParser = std::function<void(std::string_view value, ScenarioSettings& s, CsvRecord& record)>;

// A number in [low, high], or (low, high] when open_low.
SettingParser real_in(const char* name, std::optional<double> ScenarioSettings::*field, double low, double high,
                      bool open_low) {
  return [=](std::string_view value, ScenarioSettings& s, CsvRecord& record) {
    const auto v = parse_double(value);
    if (!v) return record.report(fmt::format("{} '{}' is not a finite number", name, value));
    if (open_low ? *v <= low : *v < low) {
      return record.report(fmt::format("{} must be {} {}, got {}", name, open_low ? "above" : "at least", low, *v));
    }
    if (*v > high) return record.report(fmt::format("{} must be at most {}, got {}", name, high, *v));
    s.*field = *v;
  };
}

const std::map<std::string, SettingParser, std::less<>>& setting_parsers() {
  constexpr double kUnbounded = 1e300;
  static const std::map<std::string, SettingParser, std::less<>> parsers{
      {"agvs",
       [](std::string_view value, ScenarioSettings& s, CsvRecord& record) {
         const auto v = parse_integer(value);
         if (!v || *v < 1) return record.report(fmt::format("agvs must be a whole number >= 1, got '{}'", value));
         s.agvs = static_cast<std::size_t>(*v);
       }},
      {"dispatch",
       [](std::string_view value, ScenarioSettings& s, CsvRecord& record) {
         const auto known = list_dispatchers();
         if (std::find(known.begin(), known.end(), value) == known.end()) {
           return record.report(fmt::format("unknown dispatcher '{}' (expected {})", value, join(known)));
         }
         s.dispatch = std::string(value);
       }},
      {"idle",
       [](std::string_view value, ScenarioSettings& s, CsvRecord& record) {
         s.idle = parse_idle_rule(value);
         if (!s.idle) record.report(fmt::format("unknown idle rule '{}' (expected home, nearest-park, stay)", value));
       }},
      {"battery_kwh", real_in("battery_kwh", &ScenarioSettings::battery_kwh, 0.0, kUnbounded, true)},
      {"initial_soc", real_in("initial_soc", &ScenarioSettings::initial_soc, 0.0, 1.0, false)},
      {"low_soc", real_in("low_soc", &ScenarioSettings::low_soc, 0.0, 1.0, false)},
      {"target_soc", real_in("target_soc", &ScenarioSettings::target_soc, 0.0, 0.999, false)},
      {"charge_kw", real_in("charge_kw", &ScenarioSettings::charge_kw, 0.0, kUnbounded, true)},
      {"energy",
       [](std::string_view value, ScenarioSettings& s, CsvRecord& record) {
         s.energy = parse_energy_preset(value);
         if (!s.energy) record.report(fmt::format("unknown energy model '{}' (expected paper, physical)", value));
       }},
      {"seed",
       [](std::string_view value, ScenarioSettings& s, CsvRecord& record) {
         const auto v = parse_integer(value);
         if (!v || *v < 0) return record.report(fmt::format("seed must be a whole number >= 0, got '{}'", value));
         s.seed = static_cast<std::uint64_t>(*v);
       }},
      {"max_sim_time", real_in("max_sim_time", &ScenarioSettings::max_sim_time_s, 0.0, kUnbounded, true)},
  };
  return parsers;
}

ScenarioSettings read_settings(const std::string& path, DiagnosticSink& sink) {
  ScenarioSettings settings;
  auto table = read_csv_table(path, CsvSchema{{"option", "value"}, {}}, sink);
  if (!table || !table->header_ok()) return settings;
  std::unordered_map<std::string, std::size_t> first_line;
  std::size_t low_soc_line = 0, target_soc_line = 0;
  for (std::size_t r = 0; r < table->size(); ++r) {
    CsvRecord record(*table, r, sink);
    const auto option = record.word("option", Presence::required);
    const auto value = record.word("value", Presence::required);
    if (!option) continue;
    const auto parser = setting_parsers().find(*option);
    if (parser == setting_parsers().end()) {
      record.report(fmt::format("unknown option '{}' (a scenario may set {})", *option,
                                join(scenario_setting_names())));
      continue;
    }
    const auto [it, inserted] = first_line.emplace(std::string(*option), record.line());
    if (!inserted) {
      record.report(fmt::format("option '{}' is set twice (first on line {})", *option, it->second));
      continue;
    }
    if (!value) continue;
    parser->second(*value, settings, record);
    if (*option == "low_soc") low_soc_line = record.line();
    if (*option == "target_soc") target_soc_line = record.line();
  }
  const BatteryConfig defaults;
  const double low = settings.low_soc.value_or(defaults.low_soc);
  const double target = settings.target_soc.value_or(defaults.target_soc);
  if ((settings.low_soc || settings.target_soc) && low >= target) {
    sink.add(path, settings.low_soc ? low_soc_line : target_soc_line,
             fmt::format("low_soc {} must be below target_soc {}: a charge would never end above it", low, target));
  }
  return settings;
}

// README.md's first non-blank line without a leading '#' heading marker.
std::string read_description(const fs::path& readme) {
  std::ifstream in(readme);
  std::string line;
  while (std::getline(in, line)) {
    const auto start = line.find_first_not_of("# \t");
    if (start == std::string::npos) continue;
    const auto end = line.find_last_not_of(" \t\r");
    return line.substr(start, end - start + 1);
  }
  return "";
}

void take_diagnostics(const InputError& error, DiagnosticSink& sink) {
  for (const auto& d : error.diagnostics()) sink.add(d.file, d.line, d.message);
}

}  // namespace

std::vector<std::string> scenario_setting_names() {
  return {"agvs",    "dispatch",  "idle",   "battery_kwh", "initial_soc", "low_soc",
          "target_soc", "charge_kw", "energy", "seed",        "max_sim_time"};
}

ConflictScenario load_conflict_scenario(const std::string& folder, std::span<const std::string> known_policies) {
  const fs::path dir(folder);
  if (!fs::is_directory(dir)) throw InputError(folder, 0, "no such scenario folder");
  ConflictScenario s;
  s.folder = folder;
  s.name = (dir.filename().empty() ? dir.parent_path() : dir).filename().string();
  DiagnosticSink sink;
  bool tasks_known = false;
  try {
    s.layout = load_layout_folder(folder);
    try {
      s.tasks = load_tasks((dir / "tasks.csv").string(), s.layout);
      tasks_known = true;
    } catch (const InputError& error) {
      take_diagnostics(error, sink);
    }
  } catch (const InputError& error) {
    take_diagnostics(error, sink);
    // The tasks need the layout; say at least whether the file is there.
    if (!fs::exists(dir / "tasks.csv")) sink.add((dir / "tasks.csv").string(), 0, "no such file");
  }
  s.expectations =
      read_expectations((dir / "expect.csv").string(), known_policies, s.tasks.size(), tasks_known, sink);
  if (fs::exists(dir / "settings.csv")) s.settings = read_settings((dir / "settings.csv").string(), sink);
  if (fs::exists(dir / "README.md")) s.description = read_description(dir / "README.md");
  sink.throw_if_any();
  return s;
}

std::vector<std::string> find_conflict_scenarios(const std::string& dir) {
  const fs::path root(dir);
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(dir, 0, "no such folder");
  if (fs::exists(root / "expect.csv")) return {dir};
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    if (entry.is_directory() && fs::exists(entry.path() / "expect.csv")) found.push_back(entry.path().string());
  }
  if (ec) throw InputError(dir, 0, "cannot list the folder: " + ec.message());
  if (found.empty()) throw InputError(dir, 0, "no scenario folders (subfolders holding an expect.csv)");
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace agvsim
