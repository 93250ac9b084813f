// Student-t confidence intervals (summary_stats.hpp); the t quantiles are
// core's (student_t.hpp), shared with the store's SQL views.
#include "agvsim/reports/summary_stats.hpp"

#include <cmath>
#include <limits>
#include <numeric>

namespace agvsim {

SampleSummary summarize(const std::vector<double>& values) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  SampleSummary s;
  s.n = values.size();
  if (s.n == 0) return {0, kNaN, kNaN, kNaN};
  const double n = static_cast<double>(s.n);
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (s.n < 2) {
    s.std_dev = kNaN;
    s.ci95_half_width = kNaN;
    return s;
  }
  double squares = 0.0;
  for (const double v : values) squares += (v - s.mean) * (v - s.mean);
  s.std_dev = std::sqrt(squares / (n - 1));
  s.ci95_half_width = student_t_975(s.n - 1) * s.std_dev / std::sqrt(n);
  return s;
}

}  // namespace agvsim
