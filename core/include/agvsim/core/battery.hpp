// Battery state of charge and the charger's curve. The energy model drains
// the battery; a charger refills it at constant power up to cc_until_soc and
// then tapers (constant voltage: the current falls in proportion to the
// charge still missing, so the state of charge approaches 1 exponentially).
// Defaults are for a MiR100-class AGV: ~1 kWh (24 V, 40 Ah) pack, ~600 W
// charger, to the charger below 20 %, charged to 95 %.
#pragma once

namespace agvsim {

struct BatteryConfig {
  double capacity_j = 3.6e6;        // 1 kWh
  double initial_soc = 1.0;         // state of charge at the start of the run, 0..1
  double low_soc = 0.2;             // below this, an AGV finishes its order and goes to charge
  double target_soc = 0.95;         // charging stops here
  double cc_until_soc = 0.8;        // constant power up to here, then tapering
  double charge_power_w = 600.0;    // power into the battery in the constant phase
};

// Time to charge from soc_from to soc_to (0 when soc_to <= soc_from).
// Requires soc_to < 1 when it reaches the taper (the taper never reaches 1).
double charge_duration_s(const BatteryConfig& battery, double soc_from, double soc_to);
// State of charge after charging for duration_s from soc_from (never above 1).
double soc_after_charging(const BatteryConfig& battery, double soc_from, double duration_s);

}  // namespace agvsim
