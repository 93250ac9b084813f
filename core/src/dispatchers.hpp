// The dispatchers make_dispatcher builds, and the one rule they share:
// "nearest" means the shortest empty trip by route length. docs/dispatch.md.
#pragma once

#include "agvsim/core/dispatch.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace agvsim {

std::unique_ptr<Dispatcher> make_fixed_dispatcher();
std::unique_ptr<Dispatcher> make_fifo_nearest_dispatcher();
std::unique_ptr<Dispatcher> make_energy_dispatcher(const DispatchConfig& config);

// True when the vehicle has a route to the order's pickup.
bool can_reach(const DispatchVehicle& vehicle, const DispatchOrder& order,
               const DispatchCosts& costs);

// Index into `idle` of the vehicle not yet `taken` with the shortest empty
// trip to the order (ties: lower AGV index); nullopt when none can reach it.
std::optional<std::size_t> nearest_free_vehicle(const DispatchOrder& order,
                                                std::span<const DispatchVehicle> idle,
                                                const std::vector<bool>& taken,
                                                const DispatchCosts& costs);

}  // namespace agvsim
