// "fifo-nearest": first come, first served, each order to the idle AGV with
// the shortest empty trip. The classic greedy rule of warehouse practice
// (e.g. Egbelu & Tanchoco, "Characterization of automatic guided vehicle
// dispatching rules", Int. J. Production Research 22(3), 1984: the
// "nearest vehicle" rule for work-center-initiated dispatching).
#include "dispatchers.hpp"

namespace agvsim {
namespace {

class FifoNearestDispatcher final : public Dispatcher {
 public:
  std::string_view name() const override { return "fifo-nearest"; }

  std::vector<Assignment> assign(double /*now_s*/, std::span<const DispatchOrder> waiting,
                                 std::span<const DispatchVehicle> idle,
                                 const DispatchCosts& costs) override {
    std::vector<Assignment> answer;
    std::vector<bool> taken(idle.size(), false);
    for (const DispatchOrder& order : waiting) {
      if (answer.size() == idle.size()) break;
      const std::optional<std::size_t> nearest = nearest_free_vehicle(order, idle, taken, costs);
      if (!nearest) continue;  // no free AGV reaches it: it waits, the next order may go
      taken[*nearest] = true;
      answer.push_back({order.order, idle[*nearest].agv});
    }
    return answer;
  }
};

}  // namespace

std::unique_ptr<Dispatcher> make_fifo_nearest_dispatcher() {
  return std::make_unique<FifoNearestDispatcher>();
}

}  // namespace agvsim
