#include "shift_rows.hpp"

#include "agvsim/core/gridlock_time.hpp"

#include <fmt/format.h>

#include <cstddef>
#include <string>

namespace agvsim {

ShiftInserts::ShiftInserts(const sqlite::Database& db)
    : agv_states(db, "agv_states", {"run_id", "agv", "state", "seconds"}),
      charges(db, "charges",
              {"run_id", "charge_index", "agv", "charger", "requested_s", "start_s", "end_s", "queue_s", "soc_start",
               "soc_end"}),
      breakdowns(db, "breakdowns",
                 {"run_id", "breakdown_index", "agv", "time_s", "node", "repair_node", "repaired_s"}),
      flat_batteries(db, "flat_batteries", {"run_id", "agv", "time_s", "node", "task_index", "task_id"}),
      battery_samples(db, "battery_samples", {"run_id", "sample", "time_s", "agv", "soc"}),
      charger_queue(db, "charger_queue", {"run_id", "sample", "time_s", "queue_length", "chargers_busy"}),
      rack_fill(db, "rack_fill", {"run_id", "change_index", "time_s", "node", "fill"}),
      gridlocks(db, "gridlocks",
                {"run_id", "gridlock_index", "time_s", "since_s", "freed_s", "blocked_s", "orders_affected", "agvs"}),
      gridlock_agvs(db, "gridlock_agvs", {"run_id", "gridlock_index", "agv", "node"}) {}

namespace {

// "2,5": 1-based, as deadlocks.agvs writes a cycle.
std::string agv_list(const std::vector<std::size_t>& agvs) {
  std::string text;
  for (const std::size_t agv : agvs) text += fmt::format("{}{}", text.empty() ? "" : ",", agv + 1);
  return text;
}

void write_gridlock_rows(ShiftInserts& inserts, std::int64_t run_id, const RunResult& result, const Layout& layout) {
  for (std::size_t i = 0; i < result.gridlocks.size(); ++i) {
    const GridlockRecord& g = result.gridlocks[i];
    RowWriter row(inserts.gridlocks, layout);
    row.integer(run_id).count(i).real(g.time_s).real(g.since_s).real(g.freed_s)
        .real(gridlock_blocked_s(g, result.end_s)).count(g.orders_affected);
    if (g.nodes.size() != g.agvs.size()) {
      row.fail(fmt::format("gridlock {} names {} AGVs but {} nodes", i, g.agvs.size(), g.nodes.size()));
    }
    row.text(agv_list(g.agvs)).insert();
    for (std::size_t k = 0; k < g.agvs.size(); ++k) {
      RowWriter(inserts.gridlock_agvs, layout).integer(run_id).count(i).agv(g.agvs[k]).node(g.nodes[k]).insert();
    }
  }
}

}  // namespace

void write_shift_rows(ShiftInserts& inserts, std::int64_t run_id, const RunResult& result, const Layout& layout,
                      const std::vector<Task>& tasks) {
  // Every AGV gets a row for every state, zeros included, so that a GROUP BY
  // over agv_states sees the whole fleet's time.
  for (std::size_t i = 0; i < result.agvs.size(); ++i) {
    for (int s = 0; s < kAgvStateCount; ++s) {
      const auto state = static_cast<AgvState>(s);
      RowWriter(inserts.agv_states, layout)
          .integer(run_id).agv(i).text(to_string(state)).real(result.agvs[i].state_s[static_cast<std::size_t>(s)])
          .insert();
    }
  }

  for (std::size_t i = 0; i < result.charges.size(); ++i) {
    const ChargeRecord& rec = result.charges[i];
    RowWriter row(inserts.charges, layout);
    row.integer(run_id).count(i).agv(rec.agv).node(rec.charger).real(rec.requested_s).real(rec.start_s)
        .real(rec.end_s);
    if (rec.start_s) {
      row.real(*rec.start_s - rec.requested_s);  // queue_s
    } else {
      row.null();
    }
    row.real(rec.soc_start).real(rec.soc_end).insert();
  }

  for (std::size_t i = 0; i < result.breakdowns.size(); ++i) {
    const BreakdownRecord& rec = result.breakdowns[i];
    RowWriter(inserts.breakdowns, layout)
        .integer(run_id).count(i).agv(rec.agv).real(rec.time_s).node(rec.node).node(rec.repair_node)
        .real(rec.repaired_s)
        .insert();
  }

  for (const FlatBatteryRecord& rec : result.flat_batteries) {
    RowWriter row(inserts.flat_batteries, layout);
    row.integer(run_id).agv(rec.agv).real(rec.time_s).node(rec.node);
    if (!rec.order) {
      row.null().null();
    } else if (*rec.order >= tasks.size()) {
      row.fail(fmt::format("order {} is outside the task list ({} tasks)", *rec.order, tasks.size()));
    } else {
      row.count(*rec.order).text(tasks[*rec.order].id);
    }
    row.insert();
  }

  // The largest tables of a shift (AGVs x samples rows): one statement each, reused.
  for (std::size_t i = 0; i < result.samples.size(); ++i) {
    const FleetSample& sample = result.samples[i];
    RowWriter(inserts.charger_queue, layout)
        .integer(run_id).count(i).real(sample.time_s).count(sample.charger_queue).count(sample.chargers_busy)
        .insert();
    if (sample.soc.size() != result.agvs.size()) {
      RowWriter(inserts.battery_samples, layout)
          .integer(run_id).count(i).real(sample.time_s)
          .fail(fmt::format("sample {} holds {} states of charge for a fleet of {} AGVs", i, sample.soc.size(),
                            result.agvs.size()));
    }
    for (std::size_t agv = 0; agv < sample.soc.size(); ++agv) {
      RowWriter(inserts.battery_samples, layout)
          .integer(run_id).count(i).real(sample.time_s).agv(agv).real(sample.soc[agv])
          .insert();
    }
  }

  for (std::size_t i = 0; i < result.rack_fill.size(); ++i) {
    const RackFillRecord& rec = result.rack_fill[i];
    RowWriter(inserts.rack_fill, layout)
        .integer(run_id).count(i).real(rec.time_s).node(rec.node).integer(rec.fill)
        .insert();
  }

  write_gridlock_rows(inserts, run_id, result, layout);
}

}  // namespace agvsim
