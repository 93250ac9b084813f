// `eco`: an energy-minimising fleet planner. Prioritised planning (D. Silver,
// "Cooperative Pathfinding", AIIDE 2005) with Safe Interval Path Planning
// (M. Phillips, M. Likhachev, ICRA 2011) where the cost of a plan is its
// energy under the run's energy model (SafeIntervalPlanner with a
// PlanEnergy), improved over the whole fleet by large neighbourhood search
// (J. Li, Z. Chen, D. Harabor, P. J. Stuckey, S. Koenig, "Anytime Multi-Agent
// Path Finding via Large Neighborhood Search", IJCAI 2021).
//
// What a plan costs: driving with the payload the leg carries, turning, and
// standing while it waits, from the decision to the arrival (the service at
// the goal costs the same whatever the route); plus time_weight_j_per_s per
// second of lead time. Time breaks ties. A wait is chosen over a detour
// exactly when it is cheaper in joules.
//
// The chain: the engine names only an AGV's next goal (DecisionContext::goal,
// AgvSnapshot::goal), never the goal after it. eco plans the chain it can
// infer: a leg to a load node together with the way out after the service
// (to the nearest wide aisle: the unload node is named only when loading
// ends); a loaded leg together with the drive home after the unload, parked
// there for good (an AGV with one task per shift, the paper's case, goes
// home; an AGV given another task drops that reservation and plans again);
// a leg home, parked there.
//
// The goal: where a task names several nodes for an end (the paper's six
// doors) eco picks the one its energy estimate favours (choose_endpoint)
// instead of the engine's spread over the doors.
//
// The fleet: whenever AGVs need plans at one moment they are planned
// together (the engine asks each AGV as it dispatches it, so AGVs dispatched
// together plan in dispatch order unless group_pause_s holds them): first in an order chosen for
// energy (the most expensive unhindered chain first, since delays cost it
// the most turning around others), then plan_budget_iterations rounds of
// MAPF-LNS: a random group of neighbourhood_size AGVs of the set gives up
// its plans, is replanned in random order against everyone else, and the
// new plans are kept only if the group's energy fell. The policy owns the
// random stream, seeded by the run's seed.
//
// Repair: an AGV that leaves its plan (a refused move, a breakdown, lateness)
// plans again alone against the others, as `reserve` does; with no plan it
// halts a few times and then drives the shortest route's next hop, leaving
// safety to the safety layer, so a plan failure never stops the run.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/policies/reservation_table.hpp"
#include "agvsim/policies/safe_interval_planner.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

namespace agvsim {

struct EcoPolicyConfig {
  // Search bound, safety margin, heuristic cache (moving_weight is unused:
  // the energy objective replaces it).
  SafeIntervalConfig planner;
  // Joules one second of lead time is worth; 0: energy alone, time breaks ties.
  double time_weight_j_per_s = 0.0;
  // MAPF-LNS rounds each time a group of AGVs is planned together. Counted in
  // rounds, not seconds, so that a run is the same on every machine.
  std::size_t plan_budget_iterations = 64;
  // A group's search ends early after this many rounds in a row kept nothing:
  // a small group has few distinct neighbourhoods, and replanning them again
  // only costs time. 0: always use the whole budget. On the MovingAI map
  // warehouse-10-20-10-2-1 with 100 AGVs of random-1 the same run (1,965.4
  // kJ) took 22.6 s of CPU with the whole budget and 4.3 s with 8; on the paper
  // scenario groups are of 2 to 5 AGVs and one round in 57 kept anything.
  std::size_t lns_stall_rounds = 8;
  // Safety net only: a round of planning stops after this much wall-clock
  // time even with iterations left (then, and only then, a run depends on the
  // machine's speed). 0: no cap.
  double plan_budget_s = 5.0;
  // An AGV with a new goal waits this long before it plans. The engine asks
  // each AGV as it assigns it a task, so AGVs dispatched at one instant (the
  // paper's 30 at t = 0) plan one by one in dispatch order; after a pause the
  // first to decide plans them all as one group. 0 (off) by default: on the
  // paper scenario a 1 ms pause planned the 30 as one group and LNS lowered
  // their planned energy, but the runs came out no cheaper (677.3 +- 17.1 kJ
  // over seeds 1-5 against 678.4 +- 1.6) with a longer makespan (492 s
  // against 430 s) and more refusals (21 against 6).
  double group_pause_s = 0.0;
  // AGVs replanned together in one LNS round.
  std::size_t neighbourhood_size = 4;
  // Seed of the LNS stream (the registry passes the run's seed).
  std::uint64_t seed = 1;
  // Choose among a task's candidate endpoints by energy (choose_endpoint);
  // false: the engine's choice, as for every other policy.
  bool choose_endpoints = true;
  // As in ReservePolicyConfig: the goal stays reserved this long after a
  // service, so the AGV can turn and leave.
  double departure_window_s = 5.0;
  // Halts without a plan before the shortest route's next hop is taken.
  std::size_t halts_before_fallback = 5;
  // Livelock bound, as ReservePolicyConfig::leg_patience_factor / _min_s,
  // counted from the arrival the leg's first plan promised: a plan that
  // queues at a door for minutes by choice is not a livelock.
  double leg_patience_factor = 4.0;
  double leg_patience_min_s = 120.0;
  // Ended reservations are dropped at most once per this much simulated time.
  double forget_every_s = 60.0;
  // An AGV whose plan has it stand longer than this asks again after this
  // long and replans if the table has room for an earlier arrival: plans of
  // others that were abandoned or repaired leave gaps a standing plan would
  // never see. 0: follow every planned wait to its end. On the paper
  // scenario (seed 1) 3 s gives 649.9 kJ and a makespan of 307 s against
  // 677.8 kJ and 425 s without; 10 s 654.8 kJ, 1 s 661.7 kJ, 30 s 660.0 kJ.
  double wait_recheck_s = 3.0;
};

struct EcoStats {
  std::size_t plans = 0;           // legs planned and reserved
  std::size_t repairs = 0;         // of those, made because reality left a plan
  std::size_t chained = 0;         // legs that started on a plan reserved with the leg before
  std::size_t group_rounds = 0;    // times several AGVs were planned together
  std::size_t lns_iterations = 0;  // LNS rounds run
  std::size_t lns_improvements = 0;  // rounds whose plans were kept
  std::size_t fallbacks = 0;       // decisions on the shortest route, unplanned
  std::size_t failed_searches = 0;
  std::size_t abandoned_legs = 0;
  std::size_t shortened_waits = 0;  // planned waits cut short by a replan (wait_recheck_s)
  std::size_t expansions = 0;
  double planned_energy_j = 0.0;   // energy of the plans reserved, as planned
};

class EcoPolicy final : public RoutingPolicy {
 public:
  // Keeps a reference: the layout must outlive the policy.
  explicit EcoPolicy(const Layout& layout, EcoPolicyConfig config = {});
  std::string_view name() const override { return "eco"; }
  void start_run(const WorldView& world) override;
  Decision decide(const DecisionContext& ctx) override;
  // Of several doors (say), the one with the cheapest unhindered energy from
  // here over it to where the AGV goes next, plus the stationary energy of
  // queueing behind the AGVs already bound there (eco_endpoint.cpp).
  std::optional<NodeIndex> choose_endpoint(const EndpointChoice& choice) override;

  const ReservationTable& table() const { return table_; }
  const EcoStats& stats() const { return stats_; }
  // The plan an AGV follows now (for tests), if any.
  const TimedPlan* current_plan(std::size_t agv) const;

 private:
  // What one AGV needs planned: its leg from where it stands.
  struct LegRequest {
    std::size_t agv = 0;
    NodeIndex node = kNoNode;
    double heading_rad = 0.0;
    TaskPhase phase = TaskPhase::idle;
    NodeIndex goal = kNoNode;
    double payload_kg = 0.0;
  };
  struct AgvPlan {
    NodeIndex goal = kNoNode;
    std::optional<TimedPlan> plan;
    std::vector<TimedPlan> chain;  // reserved legs after `plan`, in order
    double cost_j = 0.0;           // planned energy of plan + chain
    std::size_t at = 0;
    std::size_t unplanned_halts = 0;
    bool broken = false;
    double leg_since_s = 0.0;
    double leg_patience_s = 0.0;
    bool unplanned_leg = false;
    bool patience_set = false;  // the bound was stretched by the leg's first plan
    NodeIndex paused_for = kNoNode;  // the goal it paused for (group_pause_s)
  };

  // eco_policy.cpp: following, repair, fallback.
  void register_fleet(const WorldView& world);
  bool follows_plan(AgvPlan& p, const DecisionContext& ctx, double now_s);
  bool past_patience(AgvPlan& p, const DecisionContext& ctx, double now_s);
  Decision fallback(const DecisionContext& ctx, double now_s);
  void break_plans_at(std::size_t agv, NodeIndex node, TimeInterval during);

  // eco_fleet_plan.cpp: chains, the group, LNS.
  // Plans and reserves the leg and the chain after it; false (nothing
  // reserved but the AGV's standing) when no plan for the leg was found.
  bool plan_chain(const LegRequest& leg, double now_s, bool may_stand_over);
  // The AGVs other than `agv` that stand with a goal and no plan for it.
  std::vector<LegRequest> waiting_for_plans(const WorldView& world, const LegRequest& asking) const;
  void plan_group(std::vector<LegRequest> group, double now_s);
  void restore(const LegRequest& leg, const AgvPlan& saved, double now_s);
  // A shorter wait, if the table now has one (wait_recheck_s).
  void replan_wait(const DecisionContext& ctx, double now_s);
  double lower_bound_j(const LegRequest& leg);
  PlanEnergy energy_for(double payload_kg) const;
  std::optional<TimedPlan> search(const PlanRequest& request);
  double service_s(TaskPhase phase) const;
  NodeIndex exit_node(NodeIndex from);

  const Layout* layout_;  // not owned
  EcoPolicyConfig config_;
  ReservationTable table_;
  RoutePlanner routes_;
  std::unique_ptr<SafeIntervalPlanner> planner_;  // made at start_run: needs the motion config
  std::optional<EnergyModel> energy_;             // the run's, copied at start_run
  std::vector<AgvPlan> plans_;
  std::vector<NodeIndex> homes_;      // where each AGV stood at the first decision
  std::vector<double> payloads_kg_;   // last payload each AGV was seen carrying
  std::vector<std::optional<NodeIndex>> exit_nodes_;
  std::mt19937_64 lns_random_;
  bool fleet_registered_ = false;
  double last_forget_s_ = 0.0;
  EcoStats stats_;
};

}  // namespace agvsim
