// `reserve`: conflict-free routes planned at dispatch. Prioritised planning
// (D. Silver, "Cooperative Pathfinding", AIIDE 2005) in continuous time with
// Safe Interval Path Planning (M. Phillips, M. Likhachev, ICRA 2011).
//
// The first time an AGV asks with a new goal it plans against the reservation
// table (earlier requests win) and reserves its whole timed path; the goal
// stays reserved until the AGV plans again, since it stands there to load,
// unload or park. At each decision it drives on when the plan's departure
// time has come and halts until then otherwise. When reality leaves the plan
// (the safety layer refused a move, the AGV is elsewhere or late) it releases
// its reservations and plans again; with no plan it takes the shortest
// route's next hop and lets the safety layer keep it safe.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/policies/reservation_table.hpp"
#include "agvsim/policies/safe_interval_planner.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

namespace agvsim {

struct ReservePolicyConfig {
  // Search bound, safety margin around every reservation, heuristic cache.
  SafeIntervalConfig planner;
  // An AGV this much later than its plan's departure has left the plan (it
  // was held up by an AGV outside the table) and plans again. 0: the
  // planner's safety margin, the slack the reservations keep anyway.
  double late_tolerance_s = 0.0;
  // Reservations that have ended are dropped from the table (the past cannot
  // conflict with a plan starting now) at most once per this much simulated
  // time: dropping scans the whole table.
  double forget_every_s = 60.0;
  // With no plan (every way to the goal passes an AGV standing at its own
  // goal, reserved until it plans again) an AGV that nobody planned to pass
  // halts this many times (the motion config's halt duration each) and tries
  // again, since the blocker usually leaves after its service. Then it takes
  // the shortest route's next hop and leaves the rest to the safety layer,
  // so two AGVs waiting for each other cannot halt forever.
  std::size_t halts_before_fallback = 5;
};

// What the policy did, for tests and tuning.
struct ReserveStats {
  std::size_t plans = 0;      // plans found and reserved
  std::size_t replans = 0;    // of those, made because reality left a plan
  std::size_t fallbacks = 0;  // decisions taken on the shortest route, unplanned
  std::size_t unplanned_halts = 0;  // halts without a plan, waiting for one
};

class ReservePolicy final : public RoutingPolicy {
 public:
  // Keeps a reference: the layout must outlive the policy.
  explicit ReservePolicy(const Layout& layout, ReservePolicyConfig config = {});
  std::string_view name() const override { return "reserve"; }
  void start_run(const WorldView& world) override;
  Decision decide(const DecisionContext& ctx) override;

  const ReservationTable& table() const { return table_; }
  const ReserveStats& stats() const { return stats_; }

 private:
  struct AgvPlan {
    NodeIndex goal = kNoNode;
    std::optional<TimedPlan> plan;
    std::size_t at = 0;  // index of the step the AGV stands at
    std::size_t unplanned_halts = 0;  // in a row, for this goal
  };
  void register_fleet(const WorldView& world);
  bool follows_plan(AgvPlan& p, const DecisionContext& ctx, double now_s) const;
  void make_plan(const DecisionContext& ctx, double now_s);
  Decision fallback(const DecisionContext& ctx, double now_s);

  const Layout* layout_;  // not owned
  ReservePolicyConfig config_;
  ReservationTable table_;
  RoutePlanner routes_;
  std::unique_ptr<SafeIntervalPlanner> planner_;  // made at start_run: needs the motion config
  std::vector<AgvPlan> plans_;
  bool fleet_registered_ = false;
  double last_forget_s_ = 0.0;
  ReserveStats stats_;
};

}  // namespace agvsim
