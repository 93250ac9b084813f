// Summary statistics over repeated runs (seeds): mean, sample standard
// deviation and the half-width of a two-sided 95% confidence interval for
// the mean from Student's t distribution ("Student", The probable error of a
// mean, Biometrika 6, 1908), which small samples such as 3 seeds need.
#pragma once

#include "agvsim/core/student_t.hpp"  // student_t_975, part of this header's API

#include <cstddef>
#include <vector>

namespace agvsim {

struct SampleSummary {
  std::size_t n = 0;
  double mean = 0.0;             // NaN when n == 0
  double std_dev = 0.0;          // sample (n - 1) standard deviation; NaN when n < 2
  double ci95_half_width = 0.0;  // t(0.975, n - 1) * std_dev / sqrt(n); NaN when n < 2
};

SampleSummary summarize(const std::vector<double>& values);

}  // namespace agvsim
