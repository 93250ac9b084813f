#include "agvsim/io/sweep_file.hpp"

#include "agvsim/io/input_error.hpp"
#include "agvsim/io/text_file.hpp"

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string_view>

namespace agvsim {
namespace {

constexpr std::array<std::string_view, 9> kColumns{"job",  "layout",     "tasks", "orders",  "policy",
                                                    "dispatcher", "seed", "episodes", "params"};

// Relative paths name files next to the sweep file, so a sweep file and its
// inputs can move together.
std::string resolve(const std::string& path, const std::string& file_name) {
  if (path.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(file_name).parent_path() / path).lexically_normal().string();
}

std::optional<double> positive_double(std::string_view text) {
  const auto v = parse_double(text);
  if (!v || *v <= 0.0) return std::nullopt;
  return v;
}

void parse_param(std::string_view item, SweepParams& p, DiagnosticSink& sink, const std::string& file,
                 std::size_t line) {
  const auto eq = item.find('=');
  if (eq == std::string_view::npos) {
    sink.add(file, line, fmt::format("params: '{}' is not key=value", item));
    return;
  }
  const std::string key(item.substr(0, eq));
  const std::string value(item.substr(eq + 1));
  const auto bad = [&](std::string_view want) {
    sink.add(file, line, fmt::format("params: {}='{}' is not {}", key, value, want));
  };
  if (key == "agvs") {
    const auto v = parse_integer(value);
    if (!v || *v <= 0) return bad("a positive integer");
    p.agvs = static_cast<std::size_t>(*v);
  } else if (key == "energy") {
    if (value != "paper" && value != "physical") return bad("paper or physical");
    p.energy = value;
  } else if (key == "motion") {
    if (value != "paper" && value != "grid") return bad("paper or grid");
    p.motion = value;
  } else if (key == "epsilon") {
    const auto v = parse_double(value);
    if (!v || *v < 0.0 || *v > 1.0) return bad("a number in [0, 1]");
    p.epsilon = v;
  } else if (key == "mtbf_h") {
    const auto v = parse_double(value);
    if (!v || *v < 0.0) return bad("a number >= 0 (0: no breakdowns)");
    p.mtbf_h = v;
  } else if (key == "time_weight") {
    const auto v = parse_double(value);
    if (!v || *v < 0.0) return bad("a number >= 0 (J per s of lead time)");
    p.time_weight_j_per_s = v;
  } else if (key == "plan_budget") {
    const auto v = parse_integer(value);
    if (!v || *v < 0) return bad("a whole number >= 0");
    p.plan_budget_iterations = static_cast<std::size_t>(*v);
  } else if (key == "orders_per_seed") {
    // RATE:HOURS (',' separates the file's columns, ';' its params).
    const auto colon = value.find(':');
    const auto rate = colon == std::string::npos ? std::nullopt : positive_double(std::string_view(value).substr(0, colon));
    const auto hours = colon == std::string::npos ? std::nullopt : positive_double(std::string_view(value).substr(colon + 1));
    if (!rate || !hours) return bad("RATE:HOURS, both positive (e.g. 125:8)");
    p.orders_per_seed = SweepOrdersPerSeed{*rate, *hours};
  } else if (key == "hours" || key == "max_sim_time" || key == "battery_kwh") {
    const auto v = positive_double(value);
    if (!v) return bad("a positive number");
    (key == "hours" ? p.hours : key == "max_sim_time" ? p.max_sim_time_s : p.battery_kwh) = v;
  } else {
    sink.add(file, line,
             fmt::format("params: unknown key '{}' (known: agvs, hours, energy, motion, max_sim_time, "
                         "battery_kwh, mtbf_h, epsilon, orders_per_seed, time_weight, plan_budget)",
                         key));
  }
}

SweepParams parse_params(std::string_view text, DiagnosticSink& sink, const std::string& file, std::size_t line) {
  SweepParams p;
  std::set<std::string, std::less<>> seen;
  while (!text.empty()) {
    const auto semicolon = text.find(';');
    std::string_view item = text.substr(0, semicolon);
    text = semicolon == std::string_view::npos ? std::string_view{} : text.substr(semicolon + 1);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item.empty()) continue;
    const std::string key(item.substr(0, item.find('=')));
    if (!seen.insert(key).second) {
      sink.add(file, line, fmt::format("params: key '{}' given twice", key));
      continue;
    }
    parse_param(item, p, sink, file, line);
  }
  return p;
}

}  // namespace

std::vector<SweepJob> parse_sweep(std::string_view text, const std::string& file_name, const CsvLimits& limits) {
  const auto rows = parse_csv(text, file_name, limits);
  if (rows.empty()) throw InputError(file_name, 0, "empty sweep file: expected a header row");
  DiagnosticSink sink;
  std::map<std::string, std::size_t> column;
  for (std::size_t c = 0; c < rows[0].fields.size(); ++c) {
    const std::string& name = rows[0].fields[c];
    bool known = false;
    for (const auto k : kColumns) known = known || k == name;
    if (!known) {
      sink.add(file_name, rows[0].line, fmt::format("unknown column '{}'", name));
    } else if (!column.emplace(name, c).second) {
      sink.add(file_name, rows[0].line, fmt::format("column '{}' given twice", name));
    }
  }
  for (const char* required : {"job", "layout", "policy", "seed"}) {
    if (column.count(required) == 0) sink.add(file_name, rows[0].line, fmt::format("missing column '{}'", required));
  }
  if (column.count("tasks") == 0 && column.count("orders") == 0) {
    sink.add(file_name, rows[0].line, "missing column 'tasks' or 'orders'");
  }
  sink.throw_if_any();
  if (rows.size() == 1) throw InputError(file_name, rows[0].line, "no jobs: the sweep file holds only its header");

  std::vector<SweepJob> jobs;
  std::map<std::string, std::size_t> job_lines;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const CsvRow& row = rows[r];
    const std::size_t line = row.line;
    if (row.fields.size() != rows[0].fields.size()) {
      sink.add(file_name, line, fmt::format("{} fields, the header has {}", row.fields.size(), rows[0].fields.size()));
      continue;
    }
    const auto field = [&](const char* name) -> std::string {
      const auto it = column.find(name);
      return it == column.end() ? std::string{} : row.fields[it->second];
    };
    SweepJob job;
    job.line = line;
    job.id = field("job");
    job.layout = resolve(field("layout"), file_name);
    job.tasks = resolve(field("tasks"), file_name);
    job.orders = resolve(field("orders"), file_name);
    job.policy = field("policy");
    job.dispatcher = field("dispatcher");
    for (const char* required : {"job", "layout", "policy", "seed"}) {
      if (field(required).empty()) sink.add(file_name, line, fmt::format("{} is empty", required));
    }
    if (!job.id.empty()) {
      if (const auto [it, fresh] = job_lines.emplace(job.id, line); !fresh) {
        sink.add(file_name, line, fmt::format("job '{}' already on line {}", job.id, it->second));
      }
    }
    if (const std::string seed = field("seed"); !seed.empty()) {
      const auto v = parse_integer(seed);
      if (!v || *v < 0) {
        sink.add(file_name, line, fmt::format("seed '{}' is not an integer >= 0", seed));
      } else {
        job.seed = static_cast<std::uint64_t>(*v);
      }
    }
    if (const std::string episodes = field("episodes"); !episodes.empty()) {
      const auto v = parse_integer(episodes);
      if (!v || *v <= 0) {
        sink.add(file_name, line, fmt::format("episodes '{}' is not a positive integer", episodes));
      } else {
        job.episodes = static_cast<std::size_t>(*v);
      }
    }
    job.params = parse_params(field("params"), sink, file_name, line);
    const int sources = int{!job.tasks.empty()} + int{!job.orders.empty()} + int{job.params.orders_per_seed.has_value()};
    if (sources != 1) {
      sink.add(file_name, line, "give exactly one of tasks, orders and params orders_per_seed=RATE:HOURS");
    }
    jobs.push_back(std::move(job));
  }
  sink.throw_if_any();
  return jobs;
}

std::vector<SweepJob> read_sweep_file(const std::string& path, const CsvLimits& limits) {
  return parse_sweep(read_text_file(path, limits.max_bytes), path, limits);
}

}  // namespace agvsim
