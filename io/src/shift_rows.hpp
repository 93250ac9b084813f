// The rows a shift adds to a run: time per AGV state, charger visits,
// breakdowns, flat batteries, fleet samples and rack fill (schema version 3),
// and the progress watchdog's gridlocks (version 5). Private to the io library.
#pragma once

#include "agvsim/core/records.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"
#include "row_writer.hpp"
#include "store_tables.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace agvsim {

// The shift tables' INSERTs, compiled once per store.
struct ShiftWriters {
  explicit ShiftWriters(const sqlite::Database& db)
      : agv_states(db, kAgvStatesTable),
        charges(db, kChargesTable),
        breakdowns(db, kBreakdownsTable),
        flat_batteries(db, kFlatBatteriesTable),
        battery_samples(db, kBatterySamplesTable),
        charger_queue(db, kChargerQueueTable),
        rack_fill(db, kRackFillTable),
        gridlocks(db, kGridlocksTable),
        gridlock_agvs(db, kGridlockAgvsTable) {}
  TableWriter<decltype(kAgvStatesTable)> agv_states;
  TableWriter<decltype(kChargesTable)> charges;
  TableWriter<decltype(kBreakdownsTable)> breakdowns;
  TableWriter<decltype(kFlatBatteriesTable)> flat_batteries;
  TableWriter<decltype(kBatterySamplesTable)> battery_samples;
  TableWriter<decltype(kChargerQueueTable)> charger_queue;
  TableWriter<decltype(kRackFillTable)> rack_fill;
  TableWriter<decltype(kGridlocksTable)> gridlocks;
  TableWriter<decltype(kGridlockAgvsTable)> gridlock_agvs;
};

// Writes the shift rows of run `run_id` inside the caller's transaction;
// throws StoreError naming table and column for a value it refuses.
void write_shift_rows(ShiftWriters& writers, const std::string& store_path, std::int64_t run_id,
                      const RunResult& result, const Layout& layout, const std::vector<Task>& tasks);

}  // namespace agvsim
