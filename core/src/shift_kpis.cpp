#include "agvsim/core/shift_kpis.hpp"

#include <algorithm>
#include <cassert>
#include <numeric>
#include <vector>

namespace agvsim {
namespace {

constexpr double kSecondsPerHour = 3600.0;

// Nearest rank: the value at rank ceil(percent / 100 * n) of the sorted list.
// Integer arithmetic, so that e.g. p95 of 20 values is rank 19 exactly and
// not 20 because 0.95 * 20 came out a hair above 19.
double nearest_rank(const std::vector<double>& sorted, std::size_t percent) {
  assert(!sorted.empty() && percent > 0 && percent <= 100);
  const std::size_t rank = (percent * sorted.size() + 99) / 100;
  return sorted[rank - 1];
}

}  // namespace

ShiftKpis shift_kpis(const RunResult& result, const std::vector<std::optional<double>>& due_s) {
  assert(due_s.empty() || due_s.size() == result.tasks.size());
  ShiftKpis k;
  k.orders = result.tasks.size();

  std::vector<double> lead_s;
  for (std::size_t i = 0; i < result.tasks.size(); ++i) {
    const TaskRecord& task = result.tasks[i];
    if (task.refused) {
      assert(!task.complete_s && "a refused order cannot be completed");
      ++k.refused;
    } else if (task.complete_s) {
      lead_s.push_back(*task.complete_s - task.release_s);
      if (!due_s.empty() && due_s[i] && *task.complete_s > *due_s[i]) ++k.late;
    }
  }
  k.completed = lead_s.size();
  k.open = k.orders - k.completed - k.refused;

  k.hours = result.shift_s ? *result.shift_s / kSecondsPerHour : result.end_s / kSecondsPerHour;
  if (k.hours > 0.0) {
    k.orders_per_hour = static_cast<double>(k.completed) / k.hours;
    k.energy_per_hour_j = result.total_energy_j / k.hours;
  }

  if (!lead_s.empty()) {
    std::sort(lead_s.begin(), lead_s.end());
    k.lead_p50_s = nearest_rank(lead_s, 50);
    k.lead_p90_s = nearest_rank(lead_s, 90);
    k.lead_p95_s = nearest_rank(lead_s, 95);
    k.lead_max_s = lead_s.back();
    k.lead_mean_s = std::accumulate(lead_s.begin(), lead_s.end(), 0.0) / static_cast<double>(lead_s.size());
    k.energy_per_order_j = result.total_energy_j / static_cast<double>(k.completed);
  }

  std::array<double, kAgvStateCount> agv_seconds{};
  for (const AgvRecord& agv : result.agvs) {
    for (std::size_t s = 0; s < agv_seconds.size(); ++s) agv_seconds[s] += agv.state_s[s];
  }
  // No AGV-time at all (no fleet, or a run that ended at 0) leaves every share 0.
  if (const double total_s = std::accumulate(agv_seconds.begin(), agv_seconds.end(), 0.0); total_s > 0.0) {
    for (std::size_t s = 0; s < agv_seconds.size(); ++s) k.utilisation[s] = agv_seconds[s] / total_s;
  }

  for (const FleetSample& sample : result.samples) {
    k.max_charger_queue = std::max(k.max_charger_queue, sample.charger_queue);
  }
  k.flat_batteries = result.flat_batteries.size();
  k.breakdowns = result.breakdowns.size();
  return k;
}

}  // namespace agvsim
