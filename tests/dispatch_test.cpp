#include "agvsim/core/dispatch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <ostream>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace agvsim {

// Readable failure messages (found by argument-dependent lookup).
void PrintTo(const Assignment& a, std::ostream* os) {
  *os << "order " << a.order << " -> AGV " << a.agv;
}

namespace {

using Answer = std::vector<Assignment>;
constexpr double kUnreachable = DispatchCosts::kUnreachableCost;

// The answer by order index, for tests that do not care in which order the
// dispatcher lists its pairs.
Answer by_order(Answer answer) {
  std::sort(answer.begin(), answer.end(),
            [](const Assignment& a, const Assignment& b) { return a.order < b.order; });
  return answer;
}

// Trip lengths from a table; a pair not in it has no route. Empty trips cost
// kJoulesPerMetre per metre, loaded trips what loaded_j says (default 0).
class TableCosts final : public DispatchCosts {
 public:
  static constexpr double kJoulesPerMetre = 10.0;

  void set_trip_m(std::size_t agv, std::size_t order, double trip_m) {
    trip_m_[{agv, order}] = trip_m;
  }
  // Row per AGV 0.., column per order 0..
  void set_trips_m(const std::vector<std::vector<double>>& trips_m) {
    for (std::size_t agv = 0; agv < trips_m.size(); ++agv) {
      for (std::size_t order = 0; order < trips_m[agv].size(); ++order) {
        set_trip_m(agv, order, trips_m[agv][order]);
      }
    }
  }
  void set_loaded_j(std::size_t order, double energy_j) { loaded_j_[order] = energy_j; }

  double empty_trip_m(const DispatchVehicle& vehicle, const DispatchOrder& order) const override {
    const auto found = trip_m_.find({vehicle.agv, order.order});
    return found == trip_m_.end() ? kUnreachable : found->second;
  }
  double empty_trip_j(const DispatchVehicle& vehicle, const DispatchOrder& order) const override {
    const double trip_m = empty_trip_m(vehicle, order);
    return trip_m >= kUnreachable ? kUnreachable : kJoulesPerMetre * trip_m;
  }
  double loaded_trip_j(const DispatchOrder& order) const override {
    const auto found = loaded_j_.find(order.order);
    return found == loaded_j_.end() ? 0.0 : found->second;
  }

  // Energy the answer spends, empty plus loaded trips.
  double energy_j(const Answer& answer) const {
    double total = 0.0;
    for (const Assignment& a : answer) {
      const DispatchOrder order{.order = a.order};
      total += empty_trip_j(DispatchVehicle{.agv = a.agv}, order) + loaded_trip_j(order);
    }
    return total;
  }

 private:
  std::map<std::pair<std::size_t, std::size_t>, double> trip_m_;
  std::map<std::size_t, double> loaded_j_;
};

DispatchOrder order(std::size_t index, double release_s, std::size_t fixed_agv = 0,
                    int priority = 0) {
  return {.order = index, .release_s = release_s, .priority = priority, .fixed_agv = fixed_agv};
}

DispatchVehicle vehicle(std::size_t agv) {
  return {.agv = agv, .node = static_cast<NodeIndex>(agv)};
}

std::vector<DispatchVehicle> vehicles(std::size_t count) {
  std::vector<DispatchVehicle> idle;
  for (std::size_t agv = 0; agv < count; ++agv) idle.push_back(vehicle(agv));
  return idle;
}

std::vector<DispatchOrder> orders(std::size_t count) {
  std::vector<DispatchOrder> waiting;
  for (std::size_t i = 0; i < count; ++i) waiting.push_back(order(i, static_cast<double>(i)));
  return waiting;
}

// Below the default starvation limit, so only the batch rule acts.
constexpr double kEarly_s = 100.0;

// Greedy nearest-first (order 0 takes V0 at 1 m, order 1 V2 at 7 m, order 2
// V1 at 6 m) drives 14 m; the optimum V0-1, V1-2, V2-0 drives 12 m.
TableCosts greedy_trap_costs() {
  TableCosts costs;
  costs.set_trips_m({{1, 2, 5}, {2, 8, 6}, {4, 7, 9}});
  costs.set_loaded_j(0, 100.0);
  costs.set_loaded_j(1, 200.0);
  costs.set_loaded_j(2, 300.0);
  return costs;
}

TEST(FixedDispatcher, GivesEachIdleAgvItsOwnFirstOrderAndLeavesTheOthersWaiting) {
  const auto fixed = make_dispatcher("fixed");
  EXPECT_TRUE(fixed->uses_fixed_agv());
  TableCosts costs;
  costs.set_trips_m({{9, 9, 9, 9, 1}, {5, 5, 5, 5, 5}, {5, 5, 5, 5, 5}});
  const std::vector<DispatchOrder> waiting = {order(0, 0.0, 1), order(1, 1.0, 0), order(2, 2.0, 1),
                                              order(3, 3.0, 2), order(4, 4.0, 0)};
  // AGV 2 is busy: its order 3 waits, and nobody else takes it.
  const std::vector<DispatchVehicle> idle = {vehicle(0), vehicle(1)};
  EXPECT_EQ(fixed->assign(kEarly_s, waiting, idle, costs),
            (Answer{{.order = 1, .agv = 0}, {.order = 0, .agv = 1}}));
}

TEST(FixedDispatcher, SkipsAnOwnOrderTheAgvCannotReach) {
  TableCosts costs;
  costs.set_trip_m(0, 1, 3.0);
  const std::vector<DispatchOrder> waiting = {order(0, 0.0, 0), order(1, 1.0, 0)};
  EXPECT_EQ(make_dispatcher("fixed")->assign(kEarly_s, waiting, vehicles(1), costs),
            (Answer{{.order = 1, .agv = 0}}));
}

TEST(FifoNearestDispatcher, ServesTheOldestOrderFirstWithItsNearestAgv) {
  const auto fifo = make_dispatcher("fifo-nearest");
  EXPECT_FALSE(fifo->uses_fixed_agv());
  TableCosts costs;
  // Order 2 is the nearest to AGV 1 of all, but orders 0 and 1 came first.
  costs.set_trips_m({{8, 1, 2}, {3, 9, 1}});
  EXPECT_EQ(fifo->assign(kEarly_s, orders(3), vehicles(2), costs),
            (Answer{{.order = 0, .agv = 1}, {.order = 1, .agv = 0}}));
}

TEST(FifoNearestDispatcher, BreaksDistanceTiesByTheLowerAgvIndex) {
  TableCosts costs;
  costs.set_trip_m(2, 0, 4.0);
  costs.set_trip_m(5, 0, 4.0);
  EXPECT_EQ(make_dispatcher("fifo-nearest")
                ->assign(kEarly_s, orders(1), std::vector{vehicle(2), vehicle(5)}, costs),
            (Answer{{.order = 0, .agv = 2}}));
}

TEST(FifoNearestDispatcher, IsGreedyAndFallsIntoTheTrap) {
  const TableCosts costs = greedy_trap_costs();
  const Answer answer = make_dispatcher("fifo-nearest")->assign(kEarly_s, orders(3), vehicles(3), costs);
  EXPECT_EQ(answer, (Answer{{.order = 0, .agv = 0}, {.order = 1, .agv = 2}, {.order = 2, .agv = 1}}));
  EXPECT_DOUBLE_EQ(costs.energy_j(answer), 10.0 * 14 + 600.0);
}

TEST(EnergyDispatcher, FindsTheOptimalAssignmentWhereGreedyFails) {
  const TableCosts costs = greedy_trap_costs();
  const Answer answer = make_dispatcher("energy")->assign(kEarly_s, orders(3), vehicles(3), costs);
  EXPECT_EQ(by_order(answer),
            (Answer{{.order = 0, .agv = 2}, {.order = 1, .agv = 0}, {.order = 2, .agv = 1}}));
  EXPECT_DOUBLE_EQ(costs.energy_j(answer), 10.0 * 12 + 600.0);
}

TEST(EnergyDispatcher, OptimisesOnlyOverTheOldestBatchOfOrders) {
  TableCosts costs;
  costs.set_trips_m({{5, 4, 1}});  // the youngest order is the cheapest
  const DispatchConfig two_per_agv{.batch_factor = 2.0};
  EXPECT_EQ(make_dispatcher("energy", two_per_agv)->assign(kEarly_s, orders(3), vehicles(1), costs),
            (Answer{{.order = 1, .agv = 0}}));
  const DispatchConfig three_per_agv{.batch_factor = 3.0};
  EXPECT_EQ(make_dispatcher("energy", three_per_agv)->assign(kEarly_s, orders(3), vehicles(1), costs),
            (Answer{{.order = 2, .agv = 0}}));
}

TEST(EnergyDispatcher, TheBatchIsNeverSmallerThanTheIdleFleet) {
  TableCosts costs;
  costs.set_trips_m({{1, 2, 3}, {1, 2, 3}});
  const DispatchConfig half_per_agv{.batch_factor = 0.5};
  const Answer answer =
      make_dispatcher("energy", half_per_agv)->assign(kEarly_s, orders(3), vehicles(2), costs);
  EXPECT_EQ(answer.size(), 2u);
  for (const Assignment& a : answer) EXPECT_NE(a.order, 2u) << "order 2 is outside the batch";
}

TEST(EnergyDispatcher, TheLoadedTripDecidesWhichBatchOrderGoesNow) {
  TableCosts costs;
  costs.set_trips_m({{2, 2}});
  costs.set_loaded_j(0, 500.0);
  costs.set_loaded_j(1, 50.0);
  EXPECT_EQ(make_dispatcher("energy")->assign(kEarly_s, orders(2), vehicles(1), costs),
            (Answer{{.order = 1, .agv = 0}}));
}

TEST(EnergyDispatcher, AnOrderWaitingLongerThanTheLimitGoesBeforeCheaperOnes) {
  TableCosts costs;
  costs.set_trips_m({{50, 1}});
  const std::vector<DispatchOrder> waiting = {order(0, 50.0), order(1, 500.0)};
  const auto energy = make_dispatcher("energy", DispatchConfig{.starvation_limit_s = 900.0});
  // Waited 950 s: starved, so it goes although order 1 is far cheaper.
  EXPECT_EQ(energy->assign(1000.0, waiting, vehicles(1), costs), (Answer{{.order = 0, .agv = 0}}));
  // Waited exactly the limit, or less: the cheaper order wins.
  EXPECT_EQ(energy->assign(950.0, waiting, vehicles(1), costs), (Answer{{.order = 1, .agv = 0}}));
  EXPECT_EQ(energy->assign(600.0, waiting, vehicles(1), costs), (Answer{{.order = 1, .agv = 0}}));
}

TEST(EnergyDispatcher, StarvedOrdersGoOldestFirstEachToItsNearestAgv) {
  TableCosts costs;
  // The optimum would be 0->AGV 1, 1->AGV 0 (4 m); the rule takes the oldest
  // order's nearest AGV first, even though order 1 comes first by priority.
  costs.set_trips_m({{1, 2}, {2, 100}});
  const std::vector<DispatchOrder> waiting = {order(1, 10.0, 0, 1), order(0, 0.0, 0, 0)};
  EXPECT_EQ(by_order(make_dispatcher("energy")->assign(2000.0, waiting, vehicles(2), costs)),
            (Answer{{.order = 0, .agv = 0}, {.order = 1, .agv = 1}}));
}

TEST(EnergyDispatcher, AgvsLeftAfterTheStarvedOrdersServeTheBatch) {
  TableCosts costs;
  costs.set_trips_m({{1, 5, 3}, {2, 4, 9}});
  const std::vector<DispatchOrder> waiting = {order(0, 0.0), order(1, 1500.0), order(2, 1600.0)};
  // Order 0 is starved and takes AGV 0; AGV 1 gets the cheaper of 1 and 2.
  EXPECT_EQ(by_order(make_dispatcher("energy")->assign(2000.0, waiting, vehicles(2), costs)),
            (Answer{{.order = 0, .agv = 0}, {.order = 1, .agv = 1}}));
}

TEST(Dispatchers, NeverChooseAnUnreachablePair) {
  TableCosts costs;
  costs.set_trip_m(0, 1, 9.0);  // AGV 0 reaches only order 1
  costs.set_trip_m(1, 0, 5.0);
  costs.set_trip_m(1, 1, 1.0);  // nobody reaches order 2
  const std::vector<DispatchOrder> waiting = {order(0, 0.0, 0), order(1, 1.0, 1), order(2, 2.0, 0)};
  for (const double now_s : {kEarly_s, 5000.0}) {  // batch rule, then starvation rule
    for (const char* name : {"fifo-nearest", "energy"}) {
      EXPECT_EQ(by_order(make_dispatcher(name)->assign(now_s, waiting, vehicles(2), costs)),
            (Answer{{.order = 0, .agv = 1}, {.order = 1, .agv = 0}}))
          << name << " at " << now_s << " s";
    }
    EXPECT_EQ(make_dispatcher("fixed")->assign(now_s, waiting, vehicles(2), costs),
              (Answer{{.order = 1, .agv = 1}}));
  }
}

// On random tables with missing routes: every order and AGV at most once, no
// unreachable pair, and (for the two that are not bound to a fixed AGV) no
// idle AGV left without work while an order it reaches waits.
TEST(Dispatchers, AnswersAreConsistentOnRandomTables) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<std::size_t> count(0, 5);
  std::uniform_real_distribution<double> trip_m(1.0, 100.0);
  std::uniform_real_distribution<double> release_s(0.0, 3000.0);
  std::bernoulli_distribution has_route(0.7);
  const DispatchConfig whole_queue{.batch_factor = 100.0};
  for (int round = 0; round < 500; ++round) {
    const std::size_t fleet = count(rng);
    const std::size_t order_count = count(rng);
    TableCosts costs;
    std::vector<DispatchOrder> waiting;
    for (std::size_t o = 0; o < order_count; ++o) {
      waiting.push_back(order(o, release_s(rng), fleet == 0 ? 0 : o % fleet));
      costs.set_loaded_j(o, trip_m(rng));
      for (std::size_t agv = 0; agv < fleet; ++agv) {
        if (has_route(rng)) costs.set_trip_m(agv, o, trip_m(rng));
      }
    }
    std::sort(waiting.begin(), waiting.end(),
              [](const DispatchOrder& a, const DispatchOrder& b) { return a.release_s < b.release_s; });
    const std::vector<DispatchVehicle> idle = vehicles(fleet);
    for (const std::string& name : list_dispatchers()) {
      const Answer answer = make_dispatcher(name, whole_queue)->assign(3000.0, waiting, idle, costs);
      std::vector<bool> order_used(order_count, false);
      std::vector<bool> agv_used(fleet, false);
      for (const Assignment& a : answer) {
        ASSERT_LT(a.order, order_count);
        ASSERT_LT(a.agv, fleet);
        EXPECT_FALSE(order_used[a.order]) << name;
        EXPECT_FALSE(agv_used[a.agv]) << name;
        order_used[a.order] = agv_used[a.agv] = true;
        EXPECT_LT(costs.empty_trip_m(vehicle(a.agv), order(a.order, 0.0)), kUnreachable) << name;
      }
      if (name == "fixed") continue;
      for (std::size_t agv = 0; agv < fleet; ++agv) {
        for (std::size_t o = 0; o < order_count; ++o) {
          if (agv_used[agv] || order_used[o]) continue;
          EXPECT_GE(costs.empty_trip_m(vehicle(agv), order(o, 0.0)), kUnreachable)
              << name << ": AGV " << agv << " idles while it could serve order " << o;
        }
      }
    }
  }
}

TEST(Dispatchers, NoOrdersOrNoIdleAgvsGiveAnEmptyAnswer) {
  const TableCosts costs = greedy_trap_costs();
  for (const std::string& name : list_dispatchers()) {
    EXPECT_TRUE(make_dispatcher(name)->assign(kEarly_s, {}, vehicles(3), costs).empty()) << name;
    EXPECT_TRUE(make_dispatcher(name)->assign(kEarly_s, orders(3), {}, costs).empty()) << name;
  }
}

TEST(MakeDispatcher, BuildsEveryListedDispatcherUnderItsName) {
  EXPECT_EQ(list_dispatchers(), (std::vector<std::string>{"fixed", "fifo-nearest", "energy"}));
  for (const std::string& name : list_dispatchers()) {
    EXPECT_EQ(make_dispatcher(name)->name(), name);
  }
}

TEST(MakeDispatcher, AnUnknownNameThrowsNamingTheKnownDispatchers) {
  try {
    make_dispatcher("nearest-first");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("nearest-first"), std::string::npos) << message;
    for (const std::string& name : list_dispatchers()) {
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
}

TEST(MakeDispatcher, RejectsAConfigOutOfRange) {
  EXPECT_THROW(make_dispatcher("energy", {.batch_factor = 0.0}), std::invalid_argument);
  EXPECT_THROW(make_dispatcher("energy", {.batch_factor = std::nan("")}), std::invalid_argument);
  EXPECT_THROW(make_dispatcher("energy", {.starvation_limit_s = -1.0}), std::invalid_argument);
  EXPECT_NO_THROW(make_dispatcher(
      "energy", {.starvation_limit_s = std::numeric_limits<double>::infinity()}));
}

}  // namespace
}  // namespace agvsim
