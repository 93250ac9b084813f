// Dispatching: which waiting order goes to which idle AGV. The engine holds a
// pool of released orders and calls the dispatcher whenever an order is
// released or an AGV becomes free; any dispatcher combines with any routing
// policy, because dispatching only sets goals and routing only drives there.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

// A released order nobody serves yet.
struct DispatchOrder {
  std::size_t order = 0;       // index into the run's order list
  double release_s = 0.0;
  int priority = 0;
  std::size_t fixed_agv = 0;   // the paper's assignment: the file's agv column, else order % fleet
};

// An AGV that may take an order now: operational, charged, without an order,
// standing at a node.
struct DispatchVehicle {
  std::size_t agv = 0;
  NodeIndex node = kNoNode;
  double heading_rad = 0.0;  // which way it faces (the first turn of its trip depends on it)
};

// Trip costs the dispatcher may ask for. The engine answers from caches
// (never a fresh search per question): route distances, and energies under
// the run's energy model at cruise speed with the turns of a turn-aware
// route (core/src/dispatch_trip_energy.hpp); kUnreachableCost when there
// is no route.
class DispatchCosts {
 public:
  static constexpr double kUnreachableCost = 1e300;
  virtual ~DispatchCosts() = default;
  // Route length from where the vehicle stands to the order's pickup.
  virtual double empty_trip_m(const DispatchVehicle& vehicle, const DispatchOrder& order) const = 0;
  // Energy of that empty trip: driving, the turn from the vehicle's heading
  // and the turns on the way.
  virtual double empty_trip_j(const DispatchVehicle& vehicle, const DispatchOrder& order) const = 0;
  // Energy of driving the order's goods from pickup to drop-off, turns included.
  virtual double loaded_trip_j(const DispatchOrder& order) const = 0;
  // Standing energy the order is expected to cost whoever serves it:
  // loading, unloading and the unloadings queued at its drop-off before it
  // (docs/dispatch.md says what is and is not modelled). 0 by default.
  virtual double expected_wait_j(const DispatchOrder& /*order*/) const { return 0.0; }
  // Index into `idle` of the vehicle not yet `taken` with the shortest empty
  // trip to the order (ties: the lower AGV index); nullopt when none reaches
  // it. By default empty_trip_m of every vehicle; the engine answers with one
  // reverse search from the pickup that stops at the nearest idle AGV.
  virtual std::optional<std::size_t> nearest_vehicle(const DispatchOrder& order,
                                                     std::span<const DispatchVehicle> idle,
                                                     const std::vector<bool>& taken) const;
};

struct Assignment {
  std::size_t order = 0;
  std::size_t agv = 0;
  bool operator==(const Assignment&) const = default;
};

struct DispatchConfig {
  // energy: optimise over the first ceil(batch_factor x idle AGVs) waiting
  // orders (never fewer than the idle AGVs), so the batch stays small and old
  // orders stay in it.
  double batch_factor = 2.0;
  // energy: orders waiting longer than this go first, oldest first, each to
  // its nearest idle AGV, before the rest is optimised; without it a far
  // order could lose every round to cheaper ones and starve.
  double starvation_limit_s = 900.0;
};

class Dispatcher {
 public:
  virtual ~Dispatcher() = default;
  virtual std::string_view name() const = 0;
  // True when orders stay with their fixed AGV (the paper): the engine then
  // knows per AGV when its work is over.
  virtual bool uses_fixed_agv() const { return false; }
  // now_s is the simulated time of the round (an order has waited
  // now_s - release_s). `waiting` comes highest priority first, then oldest
  // first (then by index); `idle` by AGV index. Each order and each AGV
  // appears at most once in the answer, never in a pair the costs call
  // unreachable; an order left out keeps waiting. See docs/dispatch.md.
  virtual std::vector<Assignment> assign(double now_s, std::span<const DispatchOrder> waiting,
                                         std::span<const DispatchVehicle> idle,
                                         const DispatchCosts& costs) = 0;
};

// "fixed", "fifo-nearest", "energy"; throws std::invalid_argument for another
// name (the message lists the known ones) or a config out of range
// (batch_factor must be finite and > 0, starvation_limit_s >= 0 or infinity).
std::unique_ptr<Dispatcher> make_dispatcher(std::string_view name, DispatchConfig config = {});
std::vector<std::string> list_dispatchers();

}  // namespace agvsim
