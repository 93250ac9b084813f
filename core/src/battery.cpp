#include "agvsim/core/battery.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace agvsim {
namespace {
// In the taper the power is P * (1 - soc) / (1 - cc_until_soc), so
// d(soc)/dt = (1 - soc) / tau with tau = C * (1 - cc_until_soc) / P.
double taper_tau_s(const BatteryConfig& b) {
  return b.capacity_j * (1.0 - b.cc_until_soc) / b.charge_power_w;
}
}  // namespace

double charge_duration_s(const BatteryConfig& b, double soc_from, double soc_to) {
  assert(b.charge_power_w > 0.0 && b.capacity_j > 0.0);
  if (soc_to <= soc_from) return 0.0;
  double t = 0.0;
  if (soc_from < b.cc_until_soc) {
    const double cc_end = std::min(soc_to, b.cc_until_soc);
    t += (cc_end - soc_from) * b.capacity_j / b.charge_power_w;
    soc_from = cc_end;
  }
  if (soc_to > soc_from) {
    assert(soc_to < 1.0 && "the taper approaches full charge but never reaches it");
    t += taper_tau_s(b) * std::log((1.0 - soc_from) / (1.0 - soc_to));
  }
  return t;
}

double soc_after_charging(const BatteryConfig& b, double soc_from, double duration_s) {
  if (duration_s <= 0.0) return soc_from;
  if (soc_from < b.cc_until_soc) {
    const double cc_s = (b.cc_until_soc - soc_from) * b.capacity_j / b.charge_power_w;
    if (duration_s <= cc_s) return soc_from + duration_s * b.charge_power_w / b.capacity_j;
    duration_s -= cc_s;
    soc_from = b.cc_until_soc;
  }
  return 1.0 - (1.0 - soc_from) * std::exp(-duration_s / taper_tau_s(b));
}

}  // namespace agvsim
