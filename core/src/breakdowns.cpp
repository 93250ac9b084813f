#include "agvsim/core/breakdowns.hpp"

namespace agvsim {
namespace {
// SplitMix64's finaliser: neighbouring (seed, agv) pairs get unrelated streams.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}
}  // namespace

BreakdownStream::BreakdownStream(std::uint64_t run_seed, std::size_t agv)
    : engine_(mix(run_seed ^ mix(0xb4eac0ffeeULL + agv))) {}

double BreakdownStream::next_gap_s(double mtbf_s) {
  std::exponential_distribution<double> gap(1.0 / mtbf_s);
  return gap(engine_);
}

}  // namespace agvsim
