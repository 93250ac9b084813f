// Random breakdowns: each AGV fails after an exponentially distributed time
// (mean time between failures), waits where it stopped for a technician,
// then drives itself to the nearest repair node and is repaired there.
// Off unless mtbf_s > 0. The draws come from a stream per AGV seeded from the
// run's seed, so adding a breakdown to one AGV never changes another's.
#pragma once

#include <cstdint>
#include <random>

namespace agvsim {

struct BreakdownConfig {
  double mtbf_s = 0.0;          // 0: no breakdowns
  double response_s = 300.0;    // stopped where it failed until a technician frees it
  double repair_s = 900.0;      // at the repair node
};

// One AGV's failure times.
class BreakdownStream {
 public:
  BreakdownStream(std::uint64_t run_seed, std::size_t agv);
  // Time from now to the next failure for the given mean.
  double next_gap_s(double mtbf_s);

 private:
  std::mt19937_64 engine_;
};

}  // namespace agvsim
