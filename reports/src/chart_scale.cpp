#include "agvsim/reports/chart_scale.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace agvsim {
namespace {

// Mantissas of the allowed steps, ascending; 10 closes the decade.
constexpr std::array<double, 5> kNiceMantissas = {1.0, 2.0, 2.5, 5.0, 10.0};
// Floating error allowed when deciding that a tick lies on the data bound.
constexpr double kBoundTolerance = 1e-9;

}  // namespace

AxisTicks nice_ticks(double min_value, double max_value, std::size_t target_count) {
  if (!std::isfinite(min_value) || !std::isfinite(max_value)) {
    throw std::invalid_argument("nice_ticks: bounds must be finite");
  }
  if (min_value > max_value) std::swap(min_value, max_value);
  if (max_value - min_value <= 0.0) {
    min_value -= 0.5;
    max_value += 0.5;
  }
  const double intervals = static_cast<double>(std::max<std::size_t>(target_count, 2) - 1);
  const double raw_step = (max_value - min_value) / intervals;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  double step = magnitude * kNiceMantissas.back();
  for (const double m : kNiceMantissas) {
    if (m * magnitude >= raw_step * (1.0 - kBoundTolerance)) {
      step = m * magnitude;
      break;
    }
  }
  AxisTicks ticks;
  ticks.step = step;
  const double first = std::floor(min_value / step + kBoundTolerance) * step;
  const double last = std::ceil(max_value / step - kBoundTolerance) * step;
  const auto count = static_cast<std::size_t>(std::llround((last - first) / step)) + 1;
  ticks.values.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    double value = first + static_cast<double>(i) * step;
    // Snap away the error of first + i * step so labels and equality hold.
    value = std::round(value / step) * step;
    ticks.values.push_back(value == 0.0 ? 0.0 : value);
  }
  return ticks;
}

std::string tick_label(double value, double step) {
  int decimals = 0;
  if (step > 0.0 && std::isfinite(step)) {
    // Enough decimals for the step's last significant digit (2.5 needs one more).
    double scaled = step;
    while (decimals < 12 && std::abs(scaled - std::round(scaled)) > kBoundTolerance * std::max(1.0, scaled)) {
      scaled *= 10.0;
      ++decimals;
    }
  }
  std::string text = fmt::format("{:.{}f}", value, decimals);
  if (text.find_first_not_of("-0.") == std::string::npos && text.front() == '-') text.erase(0, 1);
  return text;
}

double LinearScale::px(double value) const {
  const double span = domain_max - domain_min;
  if (span == 0.0) return (range_min_px + range_max_px) / 2.0;
  return range_min_px + (value - domain_min) / span * (range_max_px - range_min_px);
}

}  // namespace agvsim
