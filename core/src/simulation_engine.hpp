// Private to core: the state and event handlers behind Simulation.
//
// Each AGV's state is in parts (agv_runtime.hpp); the parks, chargers and
// repair bays are three SpotPools. The files and the state they write:
//
// simulation_engine.cpp:     set-up, the event loop, accounting      status, power.soc_j/flat
// simulation_moves.cpp:      decisions, moves, waits and deadlocks   motion, wait, pending
// simulation_orders.cpp:     orders: release, stock, (un)loading     work
// simulation_dispatch.cpp:   dispatching, idle AGVs and parking      work, parks_
// simulation_battery.cpp:    batteries, chargers, the fleet sample   power, chargers_
// simulation_breakdowns.cpp: failures and repairs                    faults, repairs_
// (Sending an AGV to a charger or a bay sets its errand and goal in work.)
#pragma once

#include "agv_runtime.hpp"
#include "dispatch_trip_energy.hpp"
#include "distance_cache.hpp"
#include "spot_pool.hpp"

#include "agvsim/core/event_queue.hpp"
#include "agvsim/core/safety_layer.hpp"
#include "agvsim/graph/cul_de_sacs.hpp"
#include "agvsim/core/simulation.hpp"

#include <chrono>
#include <optional>

namespace agvsim {

// Among events at the same instant the lower kind runs first: releases of
// resources before the decisions that may want them, so a freed node is seen
// as free; order releases before the dispatch round that hands them out.
enum class EventKind : std::uint8_t {
  clear_origin,
  arrive,
  service_done,
  turn_done,
  charge_done,
  repair_done,
  technician_done,
  failure,
  release,
  dispatch,
  decide,
  sample,
};

struct SimEvent {
  EventKind kind;
  std::uint32_t agv;
  std::uint32_t value;  // node for clear_origin, task for release
};

enum class OrderState : std::uint8_t { unreleased, waiting, assigned, done, refused };

class SimulationEngine final : public WorldView {
 public:
  SimulationEngine(const Layout& layout, std::vector<Task> tasks, SimulationConfig config,
                   RoutingPolicy& policy, std::unique_ptr<DeadlockResolver> resolver,
                   std::unique_ptr<Dispatcher> dispatcher);

  void add_observer(SimulationObserver& o) { observers_.push_back(&o); }
  const std::vector<NodeIndex>& homes() const { return homes_; }
  RunResult run();

  // WorldView
  const Layout& layout() const override { return *layout_; }
  const MotionConfig& motion() const override { return config_.motion; }
  const EnergyModel& energy() const override { return energy_; }
  double now_s() const override { return queue_.now_s(); }
  std::size_t agv_count() const override { return agvs_.size(); }
  AgvSnapshot agv(std::size_t index) const override;
  std::optional<std::size_t> node_holder(NodeIndex node) const override;
  bool can_move(std::size_t agv, NodeIndex to) const override;
  double state_of_charge(std::size_t agv) const override { return current_soc(agv); }
  bool lane_open(std::size_t agv, NodeIndex to) const override;

 private:
  friend class EngineDispatchCosts;
  // Event handlers.
  void on_release(std::size_t task);
  void on_dispatch();
  void on_decide(std::size_t agv);
  void on_turn_done(std::size_t agv);
  void on_clear_origin(std::size_t agv, NodeIndex node);
  void on_arrive(std::size_t agv);
  void on_service_done(std::size_t agv);
  void on_charge_done(std::size_t agv);
  void on_failure(std::size_t agv);
  void on_technician_done(std::size_t agv);
  void on_repair_done(std::size_t agv);
  void on_sample();
  // The next sample sends a parked AGV to charge (see on_sample).
  bool sample_would_act() const;

  // Orders.
  void assign_order(std::size_t agv, std::size_t task);
  void after_order(std::size_t agv);
  bool available(std::size_t agv) const;
  void request_dispatch();
  bool no_more_work(std::size_t agv) const;
  // Steps of an AGV's life.
  void at_node(std::size_t agv);
  void arrived_at_goal(std::size_t agv);
  void become_idle(std::size_t agv);
  void go_rest(std::size_t agv, IdleRule rule);
  void start_errand(std::size_t agv);
  void send_to_charge(std::size_t agv);
  void offer_free_charger();  // a charger was freed: the queue's first able AGV gets one
  void begin_charging(std::size_t agv);
  void break_down(std::size_t agv);
  void resume_after_repair(std::size_t agv);
  void go_flat(std::size_t agv);
  void drop_plans(std::size_t agv);  // an unfinished deadlock back-off
  void claim_park(std::size_t agv, NodeIndex park);  // kNoNode: give the claim up
  void nudge_if_idle(std::size_t agv);
  double current_soc(std::size_t agv) const;
  // The park spot or charger nearest to `agv` by route that no other AGV
  // stands on or holds; kNoNode when none is free or reachable.
  NodeIndex nearest_free_park(std::size_t agv) const;
  NodeIndex nearest_free_charger(std::size_t agv) const;
  // A flat AGV stands on `node`: it blocks the spot for the rest of the run.
  bool flat_at(NodeIndex node) const;
  // A repair bay came free: the first AGV queued for one gets it.
  void offer_free_repair_bay(NodeIndex bay);
  // An AGV waiting on its way to the repair bay it holds, blocked (at the
  // end of its wait-for chain) by a broken AGV queued for a bay, hands the
  // bay to that one (hand_bay_to) and queues again.
  void serve_bay_blockers();
  void hand_bay_to(std::size_t agv, std::size_t blocker);
  // Only the sample is left: true when the run ends here (completed, or a
  // gridlock when work is undone); a shift samples on to its end instead.
  bool end_out_of_events();
  // Route length from where `agv` stands to `node`.
  double route_m(std::size_t agv, NodeIndex node) const {
    return distances_.distance_m(agvs_[agv].motion.node, node);
  }

  void decide(std::size_t agv, NodeIndex refused_to);
  void begin_maneuver(std::size_t agv, const Maneuver& m);
  void depart(std::size_t agv);
  void halt(std::size_t agv, double until_s);
  void start_wait(std::size_t agv, const Arc& arc, const struct Refusal& refusal);
  // A refused move: a new ConflictRecord (index returned), told to the observers.
  std::size_t record_conflict(std::size_t agv, const Arc& arc, const struct Refusal& refusal);
  // Closes the wait's spell (its seconds go to the AGV's wait_s and the
  // open conflict's duration_s) and the conflict with it.
  void end_wait(std::size_t agv);
  // The run ended during a move: books the part driven or turned so far.
  void book_partial_move(std::size_t agv);
  void end_stationary(std::size_t agv);
  void set_activity(std::size_t agv, AgvActivity activity);
  void close_state(std::size_t agv);
  void wake(std::size_t agv);
  void wake_all(const std::vector<std::size_t>& agvs);
  // Deadlocks and the watchdog (simulation_deadlocks.cpp).
  void detect_deadlock(std::size_t agv);
  void rotate(const Resolution& r);
  // The rotation leaves every traffic zone's rule kept (always, without zones).
  bool zones_admit(const Resolution& r) const;
  // Sends agv along `path` to a refuge (claimed for it); `record` is the
  // deadlock to close when it gets there; at the refuge it waits for the
  // `yield_to` AGVs to drive past.
  void start_back_off(std::size_t agv, const std::vector<NodeIndex>& path,
                      std::optional<std::size_t> record, const std::vector<std::size_t>& yield_to);
  // Drives (or waits for) the next node of a back-off; false when the
  // back-off is over and the AGV decides for itself.
  bool continue_back_off(std::size_t agv);
  void end_back_off(std::size_t agv);  // closes the record, gives the claims up
  bool yielding(std::size_t agv);      // at a refuge, still making way
  void note_progress();                // an errand's goal reached, a service finished
  bool work_pending() const;
  void check_progress();               // the watchdog, at every sample
  void record_gridlock();
  void finish_pending(std::size_t agv);
  void begin_pending(std::size_t agv, Action action);
  NodeIndex choose_endpoint(std::size_t agv, const std::vector<NodeIndex>& candidates) const;
  // The waiting orders a dispatcher may be offered (max_agvs_per_bay).
  std::vector<std::size_t> admissible_orders();
  bool is_bay(NodeIndex n) const;
  // The safety layer's answer, and the cul-de-sac admission rule on top.
  std::optional<Refusal> entry_refusal(std::size_t agv, NodeIndex from, const Arc& arc) const;
  ConflictKind classify(std::size_t agv, const Arc& arc, const struct Refusal& refusal) const;
  void add_travel_time(std::size_t agv, double dt);

  void add_energy(std::size_t agv, double energy_j);
  void emit(TraceKind kind, std::size_t agv, NodeIndex node, NodeIndex to = kNoNode,
            AisleIndex aisle = kNoAisle, double value = 0.0);
  void schedule(double time_s, EventKind kind, std::size_t agv, std::uint32_t value = 0);
  bool all_done() const;
  double end_time_s() const;

  const Layout* layout_;
  std::vector<Task> tasks_;
  SimulationConfig config_;
  RoutingPolicy* policy_;
  std::unique_ptr<DeadlockResolver> resolver_;
  std::unique_ptr<Dispatcher> dispatcher_;
  EnergyModel energy_;
  SafetyLayer safety_;
  CulDeSacs cul_de_sacs_;
  std::vector<std::uint32_t> bay_demand_;  // scratch of admissible_orders: AGVs bound per bay
  RackStock stock_;
  mutable DistanceCache distances_;
  mutable DispatchTripEnergy trip_energy_;  // the energy dispatcher's trips with turns
  EventQueue<SimEvent> queue_;
  std::vector<NodeIndex> homes_;
  // Each spot is held by one AGV at a time. A park spot by the AGV heading
  // there or resting there (with IdleRule::home, each AGV holds its home from
  // the start); a charger from the claim until the charge ends; a repair bay
  // from the claim until the repair ends. Chargers and repair bays queue the
  // AGVs that found none free; broken AGVs wait at a park spot meanwhile.
  SpotPool parks_;
  SpotPool chargers_;
  SpotPool repairs_;
  std::vector<std::size_t> fixed_agv_;   // per order: the paper's AGV
  std::vector<std::size_t> tasks_left_;  // per AGV (fixed dispatch): orders not yet finished
  std::vector<OrderState> order_state_;
  std::vector<std::size_t> waiting_;     // released orders nobody serves: priority, then age
  std::size_t outstanding_ = 0;          // orders not yet dispatched or refused
  std::size_t orders_finished_ = 0;      // completed or refused
  bool dispatch_scheduled_ = false;
  std::vector<BreakdownStream> failure_streams_;
  std::size_t failures_queued_ = 0;  // failure events in queue_ (see run(): they keep no finished run going)
  std::vector<AgvRuntime> agvs_;
  std::vector<SimulationObserver*> observers_;
  RunResult result_;
  std::optional<RunStatus> stop_;
  double last_progress_s_ = 0.0;
};

}  // namespace agvsim
