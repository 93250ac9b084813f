#include "agvsim/runner/shift_settings.hpp"

#include "agvsim/io/stock_io.hpp"
#include "agvsim/io/task_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace agvsim {
namespace {
constexpr double kSecondsPerHour = 3600.0;
constexpr double kSecondsPerMinute = 60.0;
}  // namespace

void apply_shift_spec(const ShiftSpec& o, bool orders, const std::string& layout_path, const Layout& layout,
                      const std::vector<Task>& tasks, SimulationConfig& config) {
  config.battery = o.battery;
  config.idle = *parse_idle_rule(o.idle);
  config.sample_interval_s = o.sample_interval_s;
  config.cul_de_sac_admission_max_nodes = o.bay_admission_nodes;
  config.max_agvs_per_bay = o.max_agvs_per_bay;
  config.breakdowns.mtbf_s = o.mtbf_h * kSecondsPerHour;
  config.breakdowns.response_s = o.response_min * kSecondsPerMinute;
  config.breakdowns.repair_s = o.repair_min * kSecondsPerMinute;
  config.stock.enabled = !o.no_stock;
  std::string stock_file = o.stock;
  if (stock_file.empty() && std::filesystem::is_directory(layout_path) &&
      std::filesystem::exists(std::filesystem::path(layout_path) / "stock.csv")) {
    stock_file = (std::filesystem::path(layout_path) / "stock.csv").string();
  }
  if (!stock_file.empty() && config.stock.enabled) config.stock.slots = load_rack_stock(stock_file, layout);
  if (o.agvs) {
    config.agv_count = o.agvs;
  } else if (orders) {
    config.agv_count = std::min(kDefaultShiftFleet, layout.nodes_of_kind(NodeKind::park).size());
  }
  if (orders && o.deadlock_retry_s > 0.0) config.unresolvable_deadlock_retry_s = o.deadlock_retry_s;
  if (o.hours > 0.0) {
    config.shift_s = o.hours * kSecondsPerHour;
  } else if (orders) {
    double last = 0.0;
    for (const Task& t : tasks) last = std::max(last, t.release_s);
    config.shift_s = std::max(1.0, std::ceil(last / kSecondsPerHour)) * kSecondsPerHour;
  }
}

KeyValues run_limit_params(const SimulationConfig& c) {
  return {{"sample_interval_s", fmt::format("{}", c.sample_interval_s)},
          {"max_sim_time_s", fmt::format("{}", c.max_sim_time_s)}};
}

std::vector<Task> load_task_file(const std::string& path, const Layout& layout, std::size_t max_tasks) {
  if (path.ends_with(".scen")) return load_movingai_scen(path, layout, max_tasks);
  return load_tasks(path, layout);
}

}  // namespace agvsim
