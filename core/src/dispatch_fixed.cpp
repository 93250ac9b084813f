// "fixed": the paper's dispatching. Every order belongs to one AGV
// (DispatchOrder::fixed_agv) and waits for it, however long; an idle AGV
// takes the first of its own waiting orders it can reach, in the order the
// engine gives (highest priority, then oldest).
#include "dispatchers.hpp"

namespace agvsim {
namespace {

class FixedDispatcher final : public Dispatcher {
 public:
  std::string_view name() const override { return "fixed"; }
  bool uses_fixed_agv() const override { return true; }

  // An order has one fixed AGV and each AGV is idle at most once, so no
  // order can be given twice.
  std::vector<Assignment> assign(double /*now_s*/, std::span<const DispatchOrder> waiting,
                                 std::span<const DispatchVehicle> idle,
                                 const DispatchCosts& costs) override {
    std::vector<Assignment> answer;
    for (const DispatchVehicle& vehicle : idle) {
      for (const DispatchOrder& order : waiting) {
        if (order.fixed_agv == vehicle.agv && can_reach(vehicle, order, costs)) {
          answer.push_back({order.order, vehicle.agv});
          break;
        }
      }
    }
    return answer;
  }
};

}  // namespace

std::unique_ptr<Dispatcher> make_fixed_dispatcher() { return std::make_unique<FixedDispatcher>(); }

}  // namespace agvsim
