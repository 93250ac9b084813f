// `reserve`: conflict-free routes planned at dispatch. Prioritised planning
// (D. Silver, "Cooperative Pathfinding", AIIDE 2005) in continuous time with
// Safe Interval Path Planning (M. Phillips, M. Likhachev, ICRA 2011).
//
// The first time an AGV asks with a new goal it plans against the reservation
// table (earlier requests win) and reserves its whole timed path. A load or
// unload goal is reserved for the service (MotionConfig's load/unload
// duration) plus a departure window, together with the way out of the narrow
// aisle after it (the engine names the next goal only when the service ends,
// so the next leg is planned then, along that way); others may plan to pass
// the node after that. The park spot at the end of the last leg is reserved
// forever (parks are spurs: nobody passes). A plan never passes its goal:
// the engine starts the service wherever the AGV first reaches it.
// At each decision it drives on when the plan's departure time has come and
// halts until then otherwise. When reality leaves the plan (the safety layer
// refused a move, the AGV is elsewhere or late, or an AGV standing in its way
// planned over it) it releases its reservations and plans again; with no
// plan it takes the shortest route's next hop and lets the safety layer keep
// it safe.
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
  // Plans minimise the run's energy model rather than arrival time: at
  // start_run planner.moving_weight is set to (P_move - P_stop) / P_stop,
  // P_move the power driving at top speed with the default payload and P_stop
  // the stationary power (7/3 under the paper's model). Waiting then beats a
  // detour that saves little time. false: planner.moving_weight as given.
  bool minimise_energy = true;
  // After a load or unload the goal stays reserved this long, so the AGV can
  // leave: turn (at most 3/4 pi, 2.4 s at the paper's 1 rad/s) and drive the
  // following gap (1 s at 1 m/s) off the node, with slack for a short wait.
  double departure_window_s = 5.0;
  // With a leg to a load or unload node, also plan and reserve the way out
  // after the service: to the nearest node reached over a wide aisle (see
  // exit_node). The next leg (planned when the service ends, when the engine
  // names its goal) finds that way free, and AGVs planned later do not queue
  // into the aisle it must leave by.
  bool reserve_exit = true;
  // When no plan leaves the node before another AGV's reservation of it
  // begins, plan as if the node stayed ours until we leave (it does: we stand
  // on it) and make the AGVs whose plans pass it plan again.
  bool stand_over_later_plans = true;
  // An AGV this much later than its plan's departure has left the plan (it
  // was held up by an AGV outside the table) and plans again. 0: the
  // planner's safety margin, the slack the reservations keep anyway.
  double late_tolerance_s = 0.0;
  // Reservations that have ended are dropped from the table (the past cannot
  // conflict with a plan starting now) at most once per this much simulated
  // time: dropping scans the whole table.
  double forget_every_s = 60.0;
  // With no plan (the search ran out of expansions, or every way to the goal
  // passes an AGV that stands outside its plan) an AGV that nobody planned to
  // pass halts this many times (the motion config's halt duration each) and tries
  // again, since the blocker usually leaves after its service. Then it takes
  // the shortest route's next hop and leaves the rest to the safety layer,
  // so two AGVs waiting for each other cannot halt forever.
  std::size_t halts_before_fallback = 5;
  // Livelock bound: an AGV still on a leg after this many times the leg's
  // unhindered driving time (and at least leg_patience_min_s) keeps planning
  // around the same reservations (circling a one-way loop while a door is
  // booked, say). It gives its reservations up and drives the rest of the
  // leg on the shortest route, leaving waits to the safety layer and
  // deadlocks to the resolver, which then make it queue or yield.
  double leg_patience_factor = 4.0;
  double leg_patience_min_s = 120.0;
};

// What the policy did, for tests and tuning.
struct ReserveStats {
  std::size_t plans = 0;      // plans found and reserved
  std::size_t replans = 0;    // of those, made because reality left a plan
  std::size_t fallbacks = 0;  // decisions taken on the shortest route, unplanned
  std::size_t unplanned_halts = 0;  // halts without a plan, waiting for one
  std::size_t exits = 0;      // ways out of a service node reserved with a leg
  std::size_t stood_over = 0;  // plans over later plans of the node it stands on
  std::size_t expansions = 0;  // search states expanded, over all searches
  std::size_t failed_searches = 0;  // searches that found no plan
  std::size_t abandoned_legs = 0;   // legs driven unplanned after the livelock bound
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
    bool broken = false;  // an AGV standing in its way planned over it
    double leg_since_s = 0.0;     // when the leg to `goal` began
    double leg_patience_s = 0.0;  // the livelock bound for this leg
    bool unplanned_leg = false;   // past the bound: no more plans for this leg
  };
  // Starts the leg bookkeeping when the goal changes; true once past the bound.
  bool past_patience(AgvPlan& p, const DecisionContext& ctx, double now_s);
  // Marks the plans of the AGVs that reserved `node` during `during` broken,
  // so that they plan again at their next decision.
  void break_plans_at(std::size_t agv, NodeIndex node, TimeInterval during);
  void register_fleet(const WorldView& world);
  bool follows_plan(AgvPlan& p, const DecisionContext& ctx, double now_s) const;
  void make_plan(const DecisionContext& ctx, double now_s);
  // One planner search, counted in the stats.
  std::optional<TimedPlan> search(const PlanRequest& request);
  // How long the AGV serves at the goal of this leg; kForever_s: it parks.
  double service_s(TaskPhase phase) const;
  // Reserves the way out of the goal of a plan, after a service of service_s.
  void reserve_exit(std::size_t agv, const TimedPlan& plan, double service_s);
  // The nearest node, by route length, reached over a wide aisle: the AGV is
  // out of the narrow aisles there and blocks nobody's way into them.
  NodeIndex exit_node(NodeIndex from);
  Decision fallback(const DecisionContext& ctx, double now_s);

  const Layout* layout_;  // not owned
  ReservePolicyConfig config_;
  ReservationTable table_;
  RoutePlanner routes_;
  std::unique_ptr<SafeIntervalPlanner> planner_;  // made at start_run: needs the motion config
  std::vector<AgvPlan> plans_;
  std::vector<std::optional<NodeIndex>> exit_nodes_;  // per node, found on first use
  bool fleet_registered_ = false;
  double last_forget_s_ = 0.0;
  ReserveStats stats_;
};

}  // namespace agvsim
