// The dispatcher registry and the nearest-vehicle rule shared by the
// dispatchers. Which dispatcher does what, and why: docs/dispatch.md.
#include "agvsim/core/dispatch.hpp"

#include "dispatchers.hpp"

#include <array>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace agvsim {
namespace {

struct DispatcherEntry {
  std::string_view name;
  std::unique_ptr<Dispatcher> (*make)(const DispatchConfig& config);
};

constexpr std::array kDispatchers = {
    DispatcherEntry{"fixed", [](const DispatchConfig&) { return make_fixed_dispatcher(); }},
    DispatcherEntry{"fifo-nearest",
                    [](const DispatchConfig&) { return make_fifo_nearest_dispatcher(); }},
    DispatcherEntry{"energy",
                    [](const DispatchConfig& config) { return make_energy_dispatcher(config); }},
};

void check_config(const DispatchConfig& config) {
  if (!(std::isfinite(config.batch_factor) && config.batch_factor > 0.0)) {
    throw std::invalid_argument("dispatch batch_factor must be a finite number > 0, got " +
                                std::to_string(config.batch_factor));
  }
  if (!(config.starvation_limit_s >= 0.0)) {
    throw std::invalid_argument("dispatch starvation_limit_s must be >= 0, got " +
                                std::to_string(config.starvation_limit_s));
  }
}

}  // namespace

std::unique_ptr<Dispatcher> make_dispatcher(std::string_view name, DispatchConfig config) {
  check_config(config);
  for (const DispatcherEntry& entry : kDispatchers) {
    if (entry.name == name) {
      std::unique_ptr<Dispatcher> dispatcher = entry.make(config);
      assert(dispatcher->name() == entry.name);
      return dispatcher;
    }
  }
  std::string known;
  for (const DispatcherEntry& entry : kDispatchers) {
    known += known.empty() ? "" : ", ";
    known += entry.name;
  }
  throw std::invalid_argument("unknown dispatcher '" + std::string(name) + "' (known: " + known +
                              ")");
}

std::vector<std::string> list_dispatchers() {
  std::vector<std::string> names;
  for (const DispatcherEntry& entry : kDispatchers) names.emplace_back(entry.name);
  return names;
}

bool can_reach(const DispatchVehicle& vehicle, const DispatchOrder& order,
               const DispatchCosts& costs) {
  return costs.empty_trip_m(vehicle, order) < DispatchCosts::kUnreachableCost;
}

std::optional<std::size_t> DispatchCosts::nearest_vehicle(const DispatchOrder& order,
                                                          std::span<const DispatchVehicle> idle,
                                                          const std::vector<bool>& taken) const {
  assert(taken.size() == idle.size());
  std::optional<std::size_t> nearest;
  double nearest_m = kUnreachableCost;
  for (std::size_t i = 0; i < idle.size(); ++i) {
    if (taken[i]) continue;
    const double trip_m = empty_trip_m(idle[i], order);
    if (trip_m >= kUnreachableCost) continue;
    if (!nearest || trip_m < nearest_m || (trip_m == nearest_m && idle[i].agv < idle[*nearest].agv)) {
      nearest = i;
      nearest_m = trip_m;
    }
  }
  return nearest;
}

std::optional<std::size_t> nearest_free_vehicle(const DispatchOrder& order,
                                                std::span<const DispatchVehicle> idle,
                                                const std::vector<bool>& taken,
                                                const DispatchCosts& costs) {
  assert(taken.size() == idle.size());
  return costs.nearest_vehicle(order, idle, taken);
}

}  // namespace agvsim
