// Cheapest route through a reservation table: A* over (node, safe interval,
// heading) states, with the engine's own move timing. The cost is the arrival
// time, plus optionally a weight on the time spent in motion (energy).
//
// M. Phillips, M. Likhachev, "SIPP: Safe Interval Path Planning for Dynamic
// Environments", ICRA 2011: a state is a node with one of its safe intervals
// (the gaps between other AGVs' reservations), reached as early as possible;
// waiting inside the interval is free, so the earliest arrival dominates.
// With a weight on motion an earlier arrival that moved longer no longer
// dominates: a state then keeps every label (arrival, time in motion) that
// no other label beats on both, as in multi-objective A* (L. Mandow,
// J. L. Pérez de la Cruz, "Multiobjective A* search with consistent
// heuristics", JACM 2010), ordered by the weighted sum.
// D. Silver, "Cooperative Pathfinding", AIIDE 2005: prioritised planning, each
// AGV against the reservations of those planned before it.
//
// Timing of a move u -> v decided at t_d, as the engine executes it
// (core/src/simulation_moves.cpp): the AGV holds v from t_d, turns on the spot
// for turn_duration_s, then drives for drive_duration_s, arriving at
// t_a = (t_d + turn) + drive; it keeps holding u until it is following_gap_m
// away, at (t_d + turn) + min(gap time, drive); a one-lane aisle carries it
// from t_d to t_a. Every hold and passage is padded by the safety margin.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/policies/reservation_table.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <unordered_map>
#include <vector>

namespace agvsim {

struct SafeIntervalConfig {
  // Search states popped before giving up with "no plan". A dead-end search
  // (the goal held forever by another AGV) stops here instead of sweeping
  // every state of a large map.
  std::size_t max_expansions = 20000;
  // Padding on both ends of every node hold and aisle passage, so that a
  // rounding difference in the engine's clock can never make two AGVs'
  // reservations touch. Two AGVs keep at least twice this apart.
  double safety_margin_s = 0.05;
  // What a plan minimises: arrival time + moving_weight * time in motion
  // (turning and driving). 0: the earliest arrival (plain SIPP). With the
  // paper's energy model, where a moving AGV draws 1 / 0.3 of a stationary
  // one, (1 - 0.3) / 0.3 makes the cost proportional to the leg's energy:
  // waiting is then preferred to a detour that saves less than 7/3 of its time.
  double moving_weight = 0.0;
  // Reverse-Dijkstra heuristic tables kept for this many goals before the
  // cache is cleared. The paper's run has about 130 distinct goals (load and
  // unload nodes, the ways out of them, park spots); a table is one double
  // per node (4 kB on the paper map).
  std::size_t heuristic_cache_goals = 256;
};

// One node of a timed plan. The first step's arrive_s is the plan's start;
// the last step (the goal) has depart_s = cleared_s = kForever_s.
struct PlanStep {
  NodeIndex node = kNoNode;
  double arrive_s = 0.0;
  double depart_s = kForever_s;   // the move to the next node starts (turn, then drive)
  double cleared_s = kForever_s;  // the node is released: a following gap away from it
};

struct TimedPlan {
  std::vector<PlanStep> steps;
  // The AGV stays at the goal until then (it serves there, then leaves);
  // kForever_s when it parks there.
  double goal_held_until_s = kForever_s;
  double goal_heading_rad = 0.0;  // on arrival at the goal
  // With PlanRequest::energy: the plan's energy from its start to its
  // arrival (driving, turning, standing), plus the time weight's share; 0
  // otherwise.
  double cost_j = 0.0;
  NodeIndex goal() const { return steps.empty() ? kNoNode : steps.back().node; }
  double arrival_s() const { return steps.empty() ? kForever_s : steps.back().arrive_s; }
};

// An energy objective for one search (the `eco` policy): the cost of a plan
// is the energy the run's model charges for it, with the payload this leg
// carries, plus time_weight_j_per_s for every second until the arrival.
// Standing costs the stationary power, a move its turn and drive energy;
// moving_weight is then ignored.
struct PlanEnergy {
  EnergyModel model;
  double payload_kg = 0.0;
  double time_weight_j_per_s = 0.0;
};

struct PlanRequest {
  std::size_t agv = 0;  // whose own reservations do not count as obstacles
  NodeIndex start = kNoNode;
  double heading_rad = 0.0;  // at the start node
  double start_s = 0.0;
  NodeIndex goal = kNoNode;
  // How long after arriving the AGV stays at the goal: the goal's safe
  // interval must last that long (plus the margin). Forever: it parks there.
  double goal_hold_s = kForever_s;
  // The start node is the AGV's until it leaves, even over later reservations
  // of other AGVs: it stands there, so theirs cannot come true (see
  // ReservationTable::reserve_standing); false keeps to them.
  bool stand_until_leaving = false;
  // Minimise this energy instead of the time cost of SafeIntervalConfig.
  std::optional<PlanEnergy> energy = std::nullopt;
};

// The move from `at` (with a heading) to the neighbour `to`, timed as the
// engine times it, relative to the decision time.
struct TimedMove {
  Maneuver maneuver;
  double turn_s = 0.0;   // on the spot, before driving
  double drive_s = 0.0;
  double clear_s = 0.0;  // after the turn, until the origin is released
};
std::optional<TimedMove> timed_move(const Layout& layout, const MotionConfig& motion,
                                    NodeIndex at, double heading_rad, NodeIndex to);

class SafeIntervalPlanner {
 public:
  // Keeps a reference: the layout must outlive the planner and stay unchanged.
  SafeIntervalPlanner(const Layout& layout, MotionConfig motion, SafeIntervalConfig config = {});
  ~SafeIntervalPlanner();
  SafeIntervalPlanner(SafeIntervalPlanner&&) noexcept;
  SafeIntervalPlanner& operator=(SafeIntervalPlanner&&) noexcept;

  // The cheapest plan (see moving_weight) that reaches the goal, without
  // passing it before, in a safe interval lasting the request's goal_hold_s
  // (forever: the AGV stays there) and never enters a node or one-lane aisle
  // during another AGV's reservation; nullopt when there is none within
  // max_expansions. Reservations of the start node already begun at start_s
  // are not obstacles: the AGV stands there, so theirs are broken plans that
  // the safety layer will refuse.
  std::optional<TimedPlan> plan(const PlanRequest& request, const ReservationTable& table);

  std::size_t last_expansions() const { return expansions_; }
  const SafeIntervalConfig& config() const { return config_; }
  const MotionConfig& motion() const { return motion_; }

 private:
  const std::vector<double>& distances_to(NodeIndex goal);
  // The search's buffers, kept between calls so that a search allocates
  // nothing once they have grown to the map's size.
  struct Search;
  // The timed moves out of a node for one arrival heading, one per arc of
  // arcs_[node] (none where the engine would take a parallel aisle instead).
  // Layout and motion never change, so they are worked out once.
  struct MovesFrom {
    std::int64_t heading_key = 0;
    std::vector<std::optional<TimedMove>> moves;
    std::vector<std::int64_t> new_heading_keys;
  };
  const MovesFrom& moves_from(NodeIndex node, double heading_rad, std::int64_t heading_key);

  const Layout* layout_;  // not owned
  MotionConfig motion_;
  SafeIntervalConfig config_;
  RoutePlanner routes_;
  std::unordered_map<NodeIndex, std::vector<double>> distance_cache_;
  std::vector<std::vector<Arc>> arcs_;              // per node, as Layout::arcs_from
  std::vector<std::vector<MovesFrom>> moves_;       // per node, per heading seen
  std::unique_ptr<Search> search_;
  std::size_t expansions_ = 0;
};

// Reserves everything the plan uses for agv, with the margin padding both
// ends: each node from the decision that heads for it until it is cleared
// (the start from the plan's start, over any broken reservation: see
// ReservationTable::reserve_standing), the goal until goal_held_until_s, each one-lane aisle
// while driven. False when something was refused; whatever was reserved stays.
bool reserve_plan(ReservationTable& table, const Layout& layout, const TimedPlan& plan,
                  std::size_t agv, double margin_s);

}  // namespace agvsim
