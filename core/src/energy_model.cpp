#include "agvsim/core/energy_model.hpp"

#include <cassert>
#include <cmath>

namespace agvsim {

std::string_view to_string(EnergyPreset preset) {
  return preset == EnergyPreset::paper ? "paper" : "physical";
}

std::optional<EnergyPreset> parse_energy_preset(std::string_view text) {
  if (text == "paper") return EnergyPreset::paper;
  if (text == "physical") return EnergyPreset::physical;
  return std::nullopt;
}

EnergyModel::EnergyModel(EnergyConfig config) : config_(config) {}

double EnergyModel::drive_j(double length_m, double speed_mps, double payload_kg,
                            bool accelerate) const {
  assert(length_m >= 0.0 && speed_mps > 0.0);
  const double duration_s = length_m / speed_mps;
  if (config_.preset == EnergyPreset::paper) return config_.moving_power_w * duration_s;
  const double mass_kg = config_.vehicle_mass_kg + payload_kg;
  const double rolling_j = mass_kg * config_.gravity_mps2 * config_.rolling_coefficient * length_m;
  const double kinetic_j = accelerate ? 0.5 * mass_kg * speed_mps * speed_mps : 0.0;
  return (rolling_j + kinetic_j) / config_.drivetrain_efficiency +
         config_.auxiliary_power_w * duration_s;
}

double EnergyModel::turn_j(double angle_rad, double omega_radps, double payload_kg) const {
  assert(omega_radps > 0.0);
  const double duration_s = std::abs(angle_rad) / omega_radps;
  if (config_.preset == EnergyPreset::paper) return config_.moving_power_w * duration_s;
  // Each wheel travels an arc of (track / 2) * angle against scrub friction.
  const double mass_kg = config_.vehicle_mass_kg + payload_kg;
  const double wheel_path_m = config_.track_width_m * std::abs(angle_rad);  // both wheels
  const double scrub_j = mass_kg * config_.gravity_mps2 * config_.scrub_coefficient * wheel_path_m;
  return scrub_j / config_.drivetrain_efficiency + config_.auxiliary_power_w * duration_s;
}

double EnergyModel::stationary_power_w() const {
  if (config_.preset == EnergyPreset::paper) {
    return config_.stationary_factor * config_.moving_power_w;
  }
  return config_.auxiliary_power_w;
}

double EnergyModel::stationary_j(double duration_s) const {
  assert(duration_s >= 0.0);
  return stationary_power_w() * duration_s;
}

}  // namespace agvsim
