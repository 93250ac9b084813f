// The 0.975 quantile of Student's t distribution ("Student", The probable
// error of a mean, Biometrika 6, 1908): the factor of a two-sided 95%
// confidence interval for a mean of few samples, such as 3 seeds. In core so
// that the reports (summary_stats.hpp) and the store's SQL views (the
// student_t table) use the same numbers.
#pragma once

#include <cstddef>

namespace agvsim {

// t(0.975, degrees_of_freedom) for degrees_of_freedom >= 1: exact table
// values to 3 decimals for 1..30, the Cornish-Fisher expansion above.
double student_t_975(std::size_t degrees_of_freedom);

}  // namespace agvsim
