// The figures a shift is judged by, computed from a run's records: the
// summary that goes in the runs table and on the terminal.
#pragma once

#include "agvsim/core/records.hpp"

#include <array>
#include <optional>

namespace agvsim {

struct ShiftKpis {
  std::size_t orders = 0;            // in the order list
  std::size_t completed = 0;
  std::size_t refused = 0;
  std::size_t open = 0;              // neither completed nor refused at the end
  double hours = 0.0;                // the shift's length if set, else the run's end
  double orders_per_hour = 0.0;      // completed / hours
  // Lead time release -> complete over completed orders (unset with none):
  // nearest-rank percentiles.
  std::optional<double> lead_p50_s, lead_p90_s, lead_p95_s, lead_max_s, lead_mean_s;
  std::optional<double> energy_per_order_j;  // total energy / completed
  double energy_per_hour_j = 0.0;            // total energy / hours
  std::size_t late = 0;                      // completed after due_s (needs the tasks' due times)
  std::array<double, kAgvStateCount> utilisation{};  // share of AGV-time per state, sums to 1
  std::size_t max_charger_queue = 0;
  std::size_t flat_batteries = 0;
  std::size_t breakdowns = 0;
};

// `due_s` per order (same length as result.tasks; unset: no due time), or empty.
ShiftKpis shift_kpis(const RunResult& result, const std::vector<std::optional<double>>& due_s = {});

}  // namespace agvsim
