// Student-t quantiles (student_t.hpp). Table values from M. Abramowitz,
// I. A. Stegun, Handbook of Mathematical Functions, Table 26.10; the
// large-sample expansion is their 26.7.5 (Cornish-Fisher).
#include "agvsim/core/student_t.hpp"

#include <array>
#include <cassert>

namespace agvsim {
namespace {

// t(0.975, df) for df = 1..30.
constexpr std::array<double, 30> kT975{
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
    2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};

constexpr double kZ975 = 1.959963984540054;  // standard normal 0.975 quantile

}  // namespace

double student_t_975(std::size_t degrees_of_freedom) {
  assert(degrees_of_freedom >= 1);
  if (degrees_of_freedom <= kT975.size()) return kT975[degrees_of_freedom - 1];
  const double z = kZ975, n = static_cast<double>(degrees_of_freedom);
  const double z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * n * n * n);
}

}  // namespace agvsim
