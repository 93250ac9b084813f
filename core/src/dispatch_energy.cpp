// "energy": a batch assignment that minimises the energy the idle AGVs spend
// on the next orders, with a starvation guard.
// References: T. Le-Anh, M. B. M. De Koster, "A review of design and control
// of automated guided vehicle systems", European Journal of Operational
// Research 171(1), 2006 (batch/assignment-based dispatching versus single
// rules); the assignment itself is a min-cost flow (assignment.hpp).
//
// Round at time now_s, with the idle AGVs and the waiting orders:
// 1. Starvation: every order that has waited longer than starvation_limit_s
//    goes, oldest release first, to its nearest free AGV (shortest empty
//    trip). Cheaper orders would otherwise win every round against a far one.
//    A starved order no free AGV reaches stays out of step 2 as well.
// 2. Batch: of the rest, the first max(free AGVs, ceil(batch_factor x free
//    AGVs)) orders in the engine's order (highest priority, then oldest) are
//    matched to the free AGVs by min_cost_assignment with cost empty_trip_j +
//    loaded_trip_j + expected_wait_j, the full energy model (driving with
//    and without payload, turns, standing: DispatchCosts); unreachable pairs
//    are forbidden. The assignment serves as many orders as it can and,
//    among those, the cheapest set: the loaded trip and the waiting do not
//    depend on the AGV, but they decide which batch orders go now when the
//    batch has more orders than free AGVs. The batch bound keeps
//    the optimisation small and keeps young cheap orders from overtaking the
//    whole queue.
#include "agvsim/core/assignment.hpp"
#include "dispatchers.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace agvsim {
namespace {

constexpr double kUnreachable = DispatchCosts::kUnreachableCost;

// Energy of serving the order with the vehicle, or kUnreachable.
double service_energy_j(const DispatchVehicle& vehicle, const DispatchOrder& order,
                        double loaded_j, const DispatchCosts& costs) {
  if (loaded_j >= kUnreachable || !can_reach(vehicle, order, costs)) return kUnreachable;
  const double empty_j = costs.empty_trip_j(vehicle, order);
  if (empty_j >= kUnreachable) return kUnreachable;
  return std::min(kUnreachable, empty_j + loaded_j);
}

class EnergyDispatcher final : public Dispatcher {
 public:
  explicit EnergyDispatcher(const DispatchConfig& config) : config_(config) {}

  std::string_view name() const override { return "energy"; }

  std::vector<Assignment> assign(double now_s, std::span<const DispatchOrder> waiting,
                                 std::span<const DispatchVehicle> idle,
                                 const DispatchCosts& costs) override {
    std::vector<Assignment> answer;
    std::vector<bool> vehicle_taken(idle.size(), false);
    std::vector<bool> order_settled(waiting.size(), false);  // assigned, or starved and unreachable
    serve_starved(now_s, waiting, idle, costs, vehicle_taken, order_settled, answer);
    if (answer.size() < idle.size()) {
      optimise_batch(waiting, idle, costs, vehicle_taken, order_settled, answer);
    }
    return answer;
  }

 private:
  void serve_starved(double now_s, std::span<const DispatchOrder> waiting,
                     std::span<const DispatchVehicle> idle, const DispatchCosts& costs,
                     std::vector<bool>& vehicle_taken, std::vector<bool>& order_settled,
                     std::vector<Assignment>& answer) const {
    std::vector<std::size_t> starved;
    for (std::size_t i = 0; i < waiting.size(); ++i) {
      if (now_s - waiting[i].release_s > config_.starvation_limit_s) starved.push_back(i);
    }
    // Oldest release first; the engine's order (priority) breaks ties.
    std::stable_sort(starved.begin(), starved.end(), [&](std::size_t a, std::size_t b) {
      return waiting[a].release_s < waiting[b].release_s;
    });
    for (const std::size_t i : starved) {
      if (answer.size() == idle.size()) return;
      order_settled[i] = true;
      const std::optional<std::size_t> nearest =
          nearest_free_vehicle(waiting[i], idle, vehicle_taken, costs);
      if (!nearest) continue;
      vehicle_taken[*nearest] = true;
      answer.push_back({waiting[i].order, idle[*nearest].agv});
    }
  }

  void optimise_batch(std::span<const DispatchOrder> waiting,
                      std::span<const DispatchVehicle> idle, const DispatchCosts& costs,
                      const std::vector<bool>& vehicle_taken,
                      const std::vector<bool>& order_settled,
                      std::vector<Assignment>& answer) const {
    std::vector<std::size_t> free_vehicles;
    for (std::size_t v = 0; v < idle.size(); ++v) {
      if (!vehicle_taken[v]) free_vehicles.push_back(v);
    }
    const std::size_t open_orders = static_cast<std::size_t>(
        std::count(order_settled.begin(), order_settled.end(), false));
    // Computed in double and capped first: batch_factor may be large.
    const double wanted = std::ceil(config_.batch_factor * static_cast<double>(free_vehicles.size()));
    const std::size_t batch_size =
        std::max(free_vehicles.size(),
                 wanted >= static_cast<double>(open_orders) ? open_orders
                                                            : static_cast<std::size_t>(wanted));
    std::vector<std::size_t> batch;
    for (std::size_t i = 0; i < waiting.size() && batch.size() < batch_size; ++i) {
      if (!order_settled[i]) batch.push_back(i);
    }
    if (batch.empty() || free_vehicles.empty()) return;

    std::vector<double> loaded_j(batch.size());
    for (std::size_t c = 0; c < batch.size(); ++c) {
      const double loaded = costs.loaded_trip_j(waiting[batch[c]]);
      loaded_j[c] = loaded >= kUnreachable ? kUnreachable : loaded + costs.expected_wait_j(waiting[batch[c]]);
    }
    std::vector<std::vector<double>> energy_j(free_vehicles.size(),
                                              std::vector<double>(batch.size()));
    // Order by order, so each pickup's cost fields are used while at hand
    // (the engine's caches are bounded and evict the least recently used).
    for (std::size_t c = 0; c < batch.size(); ++c) {
      for (std::size_t r = 0; r < free_vehicles.size(); ++r) {
        energy_j[r][c] =
            service_energy_j(idle[free_vehicles[r]], waiting[batch[c]], loaded_j[c], costs);
      }
    }
    for (const auto& [r, c] : min_cost_assignment(energy_j, kUnreachable)) {
      answer.push_back({waiting[batch[c]].order, idle[free_vehicles[r]].agv});
    }
  }

  DispatchConfig config_;
};

}  // namespace

std::unique_ptr<Dispatcher> make_energy_dispatcher(const DispatchConfig& config) {
  return std::make_unique<EnergyDispatcher>(config);
}

}  // namespace agvsim
