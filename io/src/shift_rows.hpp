// The rows a shift adds to a run: time per AGV state, charger visits,
// breakdowns, flat batteries, fleet samples and rack fill (schema version 3),
// and the progress watchdog's gridlocks (version 5). Private to the io library.
#pragma once

#include "agvsim/core/records.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/graph/layout.hpp"
#include "row_writer.hpp"

#include <cstdint>
#include <vector>

namespace agvsim {

// The shift tables' INSERTs, compiled once per store.
struct ShiftInserts {
  explicit ShiftInserts(const sqlite::Database& db);
  TableInsert agv_states;
  TableInsert charges;
  TableInsert breakdowns;
  TableInsert flat_batteries;
  TableInsert battery_samples;
  TableInsert charger_queue;
  TableInsert rack_fill;
  TableInsert gridlocks;
  TableInsert gridlock_agvs;
};

// Writes the rows of run `run_id` inside the caller's transaction; throws
// StoreError naming table and column for a value it refuses.
void write_shift_rows(ShiftInserts& inserts, std::int64_t run_id, const RunResult& result, const Layout& layout,
                      const std::vector<Task>& tasks);

}  // namespace agvsim
