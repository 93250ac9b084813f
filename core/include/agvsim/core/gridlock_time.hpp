// How long gridlocks held the fleet, the one definition the store, the
// command line and the reports share.
#pragma once

#include "agvsim/core/records.hpp"

#include <algorithm>

namespace agvsim {

// An episode blocked the fleet from its last progress (since_s) until it was
// freed, or until the run ended when it never was.
inline double gridlock_blocked_s(const GridlockRecord& g, double run_end_s) {
  return std::max(0.0, g.freed_s.value_or(run_end_s) - g.since_s);
}

// Summed over the run's episodes.
inline double gridlock_blocked_s(const RunResult& result) {
  double total_s = 0.0;
  for (const GridlockRecord& g : result.gridlocks) total_s += gridlock_blocked_s(g, result.end_s);
  return total_s;
}

}  // namespace agvsim
