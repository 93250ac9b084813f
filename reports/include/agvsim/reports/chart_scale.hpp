// Axis arithmetic for the charts: "nice" tick values (steps of 1, 2, 2.5 or
// 5 times a power of ten, after Heckbert, "Nice numbers for graph labels",
// Graphics Gems, 1990) and a linear map from data values to pixels.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace agvsim {

struct AxisTicks {
  double step = 1.0;          // distance between neighbouring ticks
  std::vector<double> values;  // ascending; the first <= the data's min, the last >= its max
};

// About `target_count` ticks spanning [min_value, max_value]. A zero-width
// range (one value) gets a range of 1 around it; NaN or infinite bounds
// throw std::invalid_argument.
AxisTicks nice_ticks(double min_value, double max_value, std::size_t target_count = 6);

// A tick value as text with as many decimals as the step needs ("0.25",
// "1.5", "200"), never "-0".
std::string tick_label(double value, double step);

// domain [domain_min, domain_max] onto [range_min_px, range_max_px]; the range
// may run backwards (y axes grow upwards on a y-down canvas).
struct LinearScale {
  double domain_min = 0.0;
  double domain_max = 1.0;
  double range_min_px = 0.0;
  double range_max_px = 1.0;

  double px(double value) const;
};

}  // namespace agvsim
