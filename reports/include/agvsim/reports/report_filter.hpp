// Which runs a report covers: the user's --policy and --run choices. Every
// filter goes into SQL as a bound parameter, never pasted into query text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace agvsim {

struct ReportFilter {
  std::vector<std::string> policies;  // empty: every policy
  std::vector<std::int64_t> runs;     // empty: every run
};

}  // namespace agvsim
