// What the checker's sweeps find, ranked so that the report lists them as the
// checker always has: by time, then the trace's inconsistencies, the node,
// aisle and zone findings, each by the index of its node, aisle or zone.
#pragma once

#include "agvsim/core/trace_check.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace agvsim::trace_check {

inline constexpr std::size_t kNoAgv = std::numeric_limits<std::size_t>::max();

enum class FindingKind : std::uint8_t { inconsistency, node, aisle, zone };

struct Finding {
  TraceViolation violation;
  FindingKind kind = FindingKind::inconsistency;
  std::uint32_t place = 0;  // the node, aisle or zone index
};
using Findings = std::vector<Finding>;

std::vector<TraceViolation> ranked_violations(Findings findings);

}  // namespace agvsim::trace_check
