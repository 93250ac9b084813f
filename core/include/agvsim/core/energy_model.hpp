// How much energy an AGV spends driving, turning and standing still.
//
// Two presets share one parameter struct:
// - paper: the paper's model (Section 4.2): a constant power while in motion
//   (driving or turning) and 0.3 of it while stationary (waiting, loading,
//   parked). The paper counts "energy per second" as its unit; we give that
//   unit a physical size, moving_power_w, so joules stay joules.
// - physical: rolling resistance of vehicle plus payload, kinetic energy to
//   accelerate (not recovered on braking), tyre scrub while turning on the
//   spot, and an auxiliary draw (computer, sensors) that never stops.
//   Defaults are for a MiR100-class AGV: 70 kg, ~100 kg payload, ~1 kWh battery.
#pragma once

#include <string_view>
#include <optional>

namespace agvsim {

enum class EnergyPreset { paper, physical };
std::string_view to_string(EnergyPreset preset);
std::optional<EnergyPreset> parse_energy_preset(std::string_view text);

struct EnergyConfig {
  EnergyPreset preset = EnergyPreset::paper;

  // paper preset
  double moving_power_w = 100.0;       // power in motion (driving or turning)
  double stationary_factor = 0.3;      // the paper: energy at rest = 0.3 of energy in motion

  // physical preset
  double vehicle_mass_kg = 70.0;
  double default_payload_kg = 100.0;   // used when a task names no payload
  double rolling_coefficient = 0.015;  // polyurethane wheels on concrete
  double gravity_mps2 = 9.81;
  double drivetrain_efficiency = 0.8;  // battery to wheel
  double auxiliary_power_w = 25.0;     // always on, stationary or not
  double scrub_coefficient = 0.1;      // tyre scrub on a turn on the spot
  double track_width_m = 0.5;          // distance between the drive wheels
  double battery_capacity_j = 3.6e6;   // 1 kWh
};

// Energy of one piece of motion or rest; payload_kg is what the AGV carries now.
class EnergyModel {
 public:
  explicit EnergyModel(EnergyConfig config = {});
  const EnergyConfig& config() const { return config_; }

  // Driving length_m at a constant cruise speed, starting and ending at rest
  // when accelerate is true (then the kinetic energy is paid once).
  double drive_j(double length_m, double speed_mps, double payload_kg, bool accelerate) const;
  // Turning on the spot by angle_rad (absolute value used) at angular speed omega.
  double turn_j(double angle_rad, double omega_radps, double payload_kg) const;
  // Standing still (waiting, loading, parked) for duration_s.
  double stationary_j(double duration_s) const;
  // Power while stationary; useful as the slope of waiting costs.
  double stationary_power_w() const;

 private:
  EnergyConfig config_;
};

}  // namespace agvsim
