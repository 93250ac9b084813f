#include "shift_rows.hpp"

#include "agvsim/core/gridlock_time.hpp"
#include "run_rows.hpp"

#include <fmt/format.h>

#include <cstddef>
#include <string>

namespace agvsim {
namespace {

void write_agv_states(ShiftWriters& writers, const RunRowsSource& source, const RunResult& result) {
  const RowConversion to(kAgvStatesTable, source.store_path);
  // Every AGV gets a row for every state, zeros included, so that a GROUP BY
  // over agv_states sees the whole fleet's time.
  for (std::size_t i = 0; i < result.agvs.size(); ++i) {
    for (int s = 0; s < kAgvStateCount; ++s) {
      writers.agv_states.insert(AgvStateRow{
          .run_id = source.run_id,
          .agv = to.agv(&AgvStateRow::agv, i),
          .state = std::string(to_string(static_cast<AgvState>(s))),
          .seconds = result.agvs[i].state_s[static_cast<std::size_t>(s)],
      });
    }
  }
}

void write_charges(ShiftWriters& writers, const RunRowsSource& source, const RunResult& result) {
  const RowConversion to(kChargesTable, source.store_path, &source.layout);
  using R = ChargeRow;
  for (std::size_t i = 0; i < result.charges.size(); ++i) {
    const ChargeRecord& rec = result.charges[i];
    writers.charges.insert(ChargeRow{
        .run_id = source.run_id,
        .charge_index = to.count(&R::charge_index, i),
        .agv = to.agv(&R::agv, rec.agv),
        .charger = to.node(&R::charger, rec.charger),
        .requested_s = rec.requested_s,
        .start_s = rec.start_s,
        .end_s = rec.end_s,
        .queue_s = rec.start_s ? std::optional<double>(*rec.start_s - rec.requested_s) : std::nullopt,
        .soc_start = rec.soc_start,
        .soc_end = rec.soc_end,
    });
  }
}

void write_breakdowns(ShiftWriters& writers, const RunRowsSource& source, const RunResult& result) {
  const RowConversion to(kBreakdownsTable, source.store_path, &source.layout);
  using R = BreakdownRow;
  for (std::size_t i = 0; i < result.breakdowns.size(); ++i) {
    const BreakdownRecord& rec = result.breakdowns[i];
    writers.breakdowns.insert(BreakdownRow{
        .run_id = source.run_id,
        .breakdown_index = to.count(&R::breakdown_index, i),
        .agv = to.agv(&R::agv, rec.agv),
        .time_s = rec.time_s,
        .node = to.node(&R::node, rec.node),
        .repair_node = to.node(&R::repair_node, rec.repair_node),
        .repaired_s = rec.repaired_s,
    });
  }
}

void write_flat_batteries(ShiftWriters& writers, const RunRowsSource& source, const RunResult& result,
                          const std::vector<Task>& tasks) {
  const RowConversion to(kFlatBatteriesTable, source.store_path, &source.layout);
  using R = FlatBatteryRow;
  for (const FlatBatteryRecord& rec : result.flat_batteries) {
    if (rec.order && *rec.order >= tasks.size()) {
      to.refuse(&R::task_index, fmt::format("order {} is outside the task list ({} tasks)", *rec.order, tasks.size()));
    }
    writers.flat_batteries.insert(FlatBatteryRow{
        .run_id = source.run_id,
        .agv = to.agv(&R::agv, rec.agv),
        .time_s = rec.time_s,
        .node = to.node(&R::node, rec.node),
        .task_index = to.count(&R::task_index, rec.order),
        .task_id = rec.order ? std::optional<std::string>(tasks[*rec.order].id) : std::nullopt,
    });
  }
}

// The largest tables of a shift (AGVs x samples rows): one statement each, reused.
void write_samples(ShiftWriters& writers, const RunRowsSource& source, const RunResult& result) {
  const RowConversion queue(kChargerQueueTable, source.store_path);
  const RowConversion battery(kBatterySamplesTable, source.store_path);
  for (std::size_t i = 0; i < result.samples.size(); ++i) {
    const FleetSample& sample = result.samples[i];
    writers.charger_queue.insert(ChargerQueueRow{
        .run_id = source.run_id,
        .sample = queue.count(&ChargerQueueRow::sample, i),
        .time_s = sample.time_s,
        .queue_length = queue.count(&ChargerQueueRow::queue_length, sample.charger_queue),
        .chargers_busy = queue.count(&ChargerQueueRow::chargers_busy, sample.chargers_busy),
    });
    if (sample.soc.size() != result.agvs.size()) {
      battery.refuse(&BatterySampleRow::agv, fmt::format("sample {} holds {} states of charge for a fleet of {} AGVs",
                                                         i, sample.soc.size(), result.agvs.size()));
    }
    for (std::size_t agv = 0; agv < sample.soc.size(); ++agv) {
      writers.battery_samples.insert(BatterySampleRow{
          .run_id = source.run_id,
          .sample = battery.count(&BatterySampleRow::sample, i),
          .time_s = sample.time_s,
          .agv = battery.agv(&BatterySampleRow::agv, agv),
          .soc = sample.soc[agv],
      });
    }
  }
}

void write_rack_fill(ShiftWriters& writers, const RunRowsSource& source, const RunResult& result) {
  const RowConversion to(kRackFillTable, source.store_path, &source.layout);
  for (std::size_t i = 0; i < result.rack_fill.size(); ++i) {
    const RackFillRecord& rec = result.rack_fill[i];
    writers.rack_fill.insert(RackFillRow{
        .run_id = source.run_id,
        .change_index = to.count(&RackFillRow::change_index, i),
        .time_s = rec.time_s,
        .node = to.node(&RackFillRow::node, rec.node),
        .fill = rec.fill,
    });
  }
}

void write_gridlocks(ShiftWriters& writers, const RunRowsSource& source, const RunResult& result) {
  const RowConversion episode(kGridlocksTable, source.store_path, &source.layout);
  const RowConversion stuck(kGridlockAgvsTable, source.store_path, &source.layout);
  for (std::size_t i = 0; i < result.gridlocks.size(); ++i) {
    const GridlockRecord& g = result.gridlocks[i];
    if (g.nodes.size() != g.agvs.size()) {
      episode.refuse(&GridlockRow::agvs,
                     fmt::format("gridlock {} names {} AGVs but {} nodes", i, g.agvs.size(), g.nodes.size()));
    }
    const std::int64_t index = episode.count(&GridlockRow::gridlock_index, i);
    writers.gridlocks.insert(GridlockRow{
        .run_id = source.run_id,
        .gridlock_index = index,
        .time_s = g.time_s,
        .since_s = g.since_s,
        .freed_s = g.freed_s,
        .blocked_s = gridlock_blocked_s(g, result.end_s),
        .orders_affected = episode.count(&GridlockRow::orders_affected, g.orders_affected),
        .agvs = agv_list(g.agvs),
    });
    for (std::size_t k = 0; k < g.agvs.size(); ++k) {
      writers.gridlock_agvs.insert(GridlockAgvRow{
          .run_id = source.run_id,
          .gridlock_index = index,
          .agv = stuck.agv(&GridlockAgvRow::agv, g.agvs[k]),
          .node = stuck.node(&GridlockAgvRow::node, g.nodes[k]),
      });
    }
  }
}

}  // namespace

void write_shift_rows(ShiftWriters& writers, const std::string& store_path, std::int64_t run_id,
                      const RunResult& result, const Layout& layout, const std::vector<Task>& tasks) {
  const RunRowsSource source{store_path, layout, run_id};
  write_agv_states(writers, source, result);
  write_charges(writers, source, result);
  write_breakdowns(writers, source, result);
  write_flat_batteries(writers, source, result, tasks);
  write_samples(writers, source, result);
  write_rack_fill(writers, source, result);
  write_gridlocks(writers, source, result);
}

}  // namespace agvsim
