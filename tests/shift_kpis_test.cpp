// shift_kpis: the figures a shift is judged by, from hand-made run records
// whose answers are worked out in the comments.
#include "agvsim/core/shift_kpis.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <optional>
#include <vector>

namespace agvsim {
namespace {

TaskRecord completed_order(double release_s, double complete_s) {
  TaskRecord t;
  t.release_s = release_s;
  t.start_s = release_s;
  t.pickup_s = release_s;
  t.complete_s = complete_s;
  return t;
}

TaskRecord open_order(double release_s) {
  TaskRecord t;
  t.release_s = release_s;
  return t;
}

TaskRecord refused_order(double release_s) {
  TaskRecord t;
  t.release_s = release_s;
  t.refused = "rack R3 is empty";
  return t;
}

// Lead times 10, 20, ..., 200 s (twenty orders), released at 0, listed out of order.
RunResult twenty_orders() {
  RunResult r;
  for (int i = 20; i >= 1; --i) r.tasks.push_back(completed_order(5.0, 5.0 + 10.0 * i));
  return r;
}

double state_share(const ShiftKpis& k, AgvState state) { return k.utilisation[static_cast<std::size_t>(state)]; }

TEST(ShiftKpis, LeadTimePercentilesAreNearestRankOfTheSortedList) {
  const ShiftKpis k = shift_kpis(twenty_orders());
  // Ranks ceil(0.5*20)=10, ceil(0.9*20)=18, ceil(0.95*20)=19 of 10, 20, ..., 200.
  EXPECT_EQ(k.lead_p50_s, 100.0);
  EXPECT_EQ(k.lead_p90_s, 180.0);
  EXPECT_EQ(k.lead_p95_s, 190.0);
  EXPECT_EQ(k.lead_max_s, 200.0);
  EXPECT_EQ(k.lead_mean_s, 105.0);  // (10 + 200) / 2
}

TEST(ShiftKpis, PercentilesOfAShortListRoundTheRankUp) {
  RunResult r;
  for (const double lead_s : {7.0, 3.0, 5.0}) r.tasks.push_back(completed_order(0.0, lead_s));
  const ShiftKpis k = shift_kpis(r);
  // Sorted 3, 5, 7: ranks ceil(1.5)=2, ceil(2.7)=3, ceil(2.85)=3.
  EXPECT_EQ(k.lead_p50_s, 5.0);
  EXPECT_EQ(k.lead_p90_s, 7.0);
  EXPECT_EQ(k.lead_p95_s, 7.0);
  EXPECT_EQ(k.lead_mean_s, 5.0);
}

TEST(ShiftKpis, CountsCompletedRefusedAndOpenOrdersAndLeavesLeadTimesOfOnlyTheCompleted) {
  RunResult r;
  r.tasks = {completed_order(0.0, 30.0), refused_order(10.0), open_order(20.0), completed_order(40.0, 50.0),
             refused_order(60.0), open_order(70.0), open_order(80.0)};
  const ShiftKpis k = shift_kpis(r);
  EXPECT_EQ(k.orders, 7U);
  EXPECT_EQ(k.completed, 2U);
  EXPECT_EQ(k.refused, 2U);
  EXPECT_EQ(k.open, 3U);
  EXPECT_EQ(k.lead_max_s, 30.0);
  EXPECT_EQ(k.lead_mean_s, 20.0);  // (30 + 10) / 2
}

TEST(ShiftKpis, WithoutACompletedOrderLeadTimesAndEnergyPerOrderAreUnset) {
  RunResult r;
  r.end_s = 3600.0;
  r.total_energy_j = 500.0;
  r.tasks = {open_order(0.0), refused_order(1.0)};
  const ShiftKpis k = shift_kpis(r);
  EXPECT_FALSE(k.lead_p50_s);
  EXPECT_FALSE(k.lead_p90_s);
  EXPECT_FALSE(k.lead_p95_s);
  EXPECT_FALSE(k.lead_max_s);
  EXPECT_FALSE(k.lead_mean_s);
  EXPECT_FALSE(k.energy_per_order_j);
  EXPECT_EQ(k.orders_per_hour, 0.0);
  EXPECT_EQ(k.energy_per_hour_j, 500.0);
}

TEST(ShiftKpis, RatesAreOverTheShiftLengthWhenOneWasSet) {
  RunResult r = twenty_orders();
  r.total_energy_j = 80'000.0;
  r.end_s = 9000.0;      // the last AGV parked after the shift ...
  r.shift_s = 7200.0;    // ... of two hours
  const ShiftKpis k = shift_kpis(r);
  EXPECT_EQ(k.hours, 2.0);
  EXPECT_EQ(k.orders_per_hour, 10.0);
  EXPECT_EQ(k.energy_per_hour_j, 40'000.0);
  EXPECT_EQ(k.energy_per_order_j, 4'000.0);
}

TEST(ShiftKpis, RatesAreOverTheRunsEndWithoutAShift) {
  RunResult r = twenty_orders();
  r.total_energy_j = 80'000.0;
  r.end_s = 1800.0;
  const ShiftKpis k = shift_kpis(r);
  EXPECT_EQ(k.hours, 0.5);
  EXPECT_EQ(k.orders_per_hour, 40.0);
  EXPECT_EQ(k.energy_per_hour_j, 160'000.0);
}

TEST(ShiftKpis, ARunOfNoTimeHasZeroRatesInsteadOfInfinities) {
  RunResult r = twenty_orders();
  r.total_energy_j = 10.0;
  const ShiftKpis k = shift_kpis(r);
  EXPECT_EQ(k.hours, 0.0);
  EXPECT_EQ(k.orders_per_hour, 0.0);
  EXPECT_EQ(k.energy_per_hour_j, 0.0);
  EXPECT_EQ(k.energy_per_order_j, 0.5);
}

TEST(ShiftKpis, UtilisationIsEachStatesShareOfTheFleetsTimeAndSumsToOne) {
  RunResult r;
  r.end_s = 100.0;
  AgvRecord busy;
  busy.state_s[static_cast<std::size_t>(AgvState::moving)] = 40.0;
  busy.state_s[static_cast<std::size_t>(AgvState::loaded)] = 30.0;
  busy.state_s[static_cast<std::size_t>(AgvState::charging)] = 30.0;
  AgvRecord lazy;
  lazy.state_s[static_cast<std::size_t>(AgvState::parked)] = 90.0;
  lazy.state_s[static_cast<std::size_t>(AgvState::moving)] = 10.0;
  r.agvs = {busy, lazy};
  const ShiftKpis k = shift_kpis(r);
  // 200 AGV-seconds: moving 50, loaded 30, charging 30, parked 90.
  EXPECT_DOUBLE_EQ(state_share(k, AgvState::moving), 0.25);
  EXPECT_DOUBLE_EQ(state_share(k, AgvState::loaded), 0.15);
  EXPECT_DOUBLE_EQ(state_share(k, AgvState::charging), 0.15);
  EXPECT_DOUBLE_EQ(state_share(k, AgvState::parked), 0.45);
  EXPECT_EQ(state_share(k, AgvState::broken), 0.0);
  EXPECT_DOUBLE_EQ(std::accumulate(k.utilisation.begin(), k.utilisation.end(), 0.0), 1.0);
}

TEST(ShiftKpis, AFleetWithNoTimeHasNoUtilisation) {
  RunResult r;
  r.agvs.resize(3);
  const ShiftKpis k = shift_kpis(r);
  for (const double share : k.utilisation) EXPECT_EQ(share, 0.0);
}

TEST(ShiftKpis, LateOrdersAreCompletedAfterTheirDueTime) {
  RunResult r;
  r.tasks = {completed_order(0.0, 50.0),   // due 60: on time
             completed_order(0.0, 60.0),   // due 60: on time (not after)
             completed_order(0.0, 61.0),   // due 60: late
             completed_order(0.0, 500.0),  // no due time: never late
             open_order(0.0)};             // due 10 and open: not counted, it was not completed
  const std::vector<std::optional<double>> due_s = {60.0, 60.0, 60.0, std::nullopt, 10.0};
  EXPECT_EQ(shift_kpis(r, due_s).late, 1U);
  EXPECT_EQ(shift_kpis(r).late, 0U);  // without due times nothing is late
}

TEST(ShiftKpis, CountsChargerQueueFlatBatteriesAndBreakdowns) {
  RunResult r;
  r.samples = {{0.0, {1.0}, 0, 0}, {60.0, {0.5}, 3, 2}, {120.0, {0.4}, 1, 2}};
  r.flat_batteries = {{0, 100.0, 4, std::nullopt}};
  r.breakdowns = {{0, 10.0, 2, kNoNode, 20.0}, {1, 30.0, 5, 6, std::nullopt}};
  const ShiftKpis k = shift_kpis(r);
  EXPECT_EQ(k.max_charger_queue, 3U);
  EXPECT_EQ(k.flat_batteries, 1U);
  EXPECT_EQ(k.breakdowns, 2U);
}

}  // namespace
}  // namespace agvsim
