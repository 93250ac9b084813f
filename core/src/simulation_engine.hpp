// Private to core: the state and event handlers behind Simulation.
//
// simulation_engine.cpp: set-up, the event loop, arrival at a goal, accounting.
// simulation_moves.cpp:  decisions, moves, waits and deadlocks.
// simulation_orders.cpp: order release, stock check, assignment, loading and unloading.
// simulation_dispatch.cpp: dispatching, idle AGVs and parking.
// simulation_battery.cpp: batteries, chargers, the fleet sample.
// simulation_breakdowns.cpp: failures and repairs.
#pragma once

#include "distance_cache.hpp"

#include "agvsim/core/event_queue.hpp"
#include "agvsim/core/safety_layer.hpp"
#include "agvsim/core/simulation.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <deque>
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

// Position of a node in one of the engine's node lists (chargers, repair bays).
inline std::size_t index_of(const std::vector<NodeIndex>& nodes, NodeIndex node) {
  const auto it = std::find(nodes.begin(), nodes.end(), node);
  assert(it != nodes.end());
  return static_cast<std::size_t>(it - nodes.begin());
}

// What the AGV's current goal is for.
enum class Errand : std::uint8_t { none, order, park, charge, repair };

enum class OrderState : std::uint8_t { unreleased, waiting, assigned, done, refused };

struct AgvRuntime {
  NodeIndex node = kNoNode;
  double heading_rad = 0.0;
  AgvActivity activity = AgvActivity::idle;
  TaskPhase phase = TaskPhase::idle;
  Errand errand = Errand::none;
  std::optional<std::size_t> task;
  NodeIndex goal = kNoNode;
  double payload_kg = 0.0;
  double since_s = 0.0;  // start of the current stationary spell (energy)
  AgvState state = AgvState::parked;
  double state_since_s = 0.0;
  // The move in progress.
  std::optional<Maneuver> move;
  NodeIndex move_from = kNoNode;
  double move_speed_mps = 0.0;
  std::deque<NodeIndex> refuge_path;  // backing off a deadlock: nodes still to drive
  std::optional<std::size_t> deadlock;  // record to close when the back-off ends
  // Waiting for the safety layer.
  std::optional<std::size_t> waiting_for;  // blocker AGV
  NodeIndex waiting_to = kNoNode;          // the node it wants to enter
  std::optional<std::size_t> open_conflict;
  bool decide_scheduled = false;
  std::optional<std::size_t> last_conflict;  // refused in this decision round
  double paused_for_dispatch_s = -1.0;  // last instant it stopped to let the dispatcher act
  // The transition the policy will observe at the next decision point.
  std::optional<Transition> pending;
  double pending_energy_start_j = 0.0;
  double pending_start_s = 0.0;
  // Battery, chargers, parking, breakdowns.
  double soc_j = 0.0;
  bool flat = false;  // ran empty: stops at the next node for good
  NodeIndex park_claim = kNoNode;
  NodeIndex charger = kNoNode;  // claimed charger
  std::optional<std::size_t> charge;  // open ChargeRecord
  bool queued_for_charger = false;
  bool failure_pending = false;  // failed while moving or loading: stops at the next chance
  std::optional<std::size_t> breakdown;  // open BreakdownRecord
};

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
  // Parks, chargers and repair bays: the one nearest to `agv` by route among
  // the candidates `is_free(k)` accepts (each kind has its own rule of who
  // holds a spot); kNoNode when none is free or reachable.
  template <class IsFree>
  NodeIndex nearest_by_route(std::size_t agv, const std::vector<NodeIndex>& candidates, IsFree is_free) const {
    NodeIndex best = kNoNode;
    double best_d = kUnreachable;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (!is_free(k)) continue;
      const double d = distances_.distance_m(agvs_[agv].node, candidates[k]);
      if (d < best_d) {
        best = candidates[k];
        best_d = d;
      }
    }
    return best;
  }
  // A park spot or charger no other AGV stands on or has claimed.
  NodeIndex nearest_free_park(std::size_t agv) const;
  NodeIndex nearest_free_charger(std::size_t agv) const;

  void decide(std::size_t agv, NodeIndex refused_to);
  void begin_maneuver(std::size_t agv, const Maneuver& m);
  void depart(std::size_t agv);
  void halt(std::size_t agv, double until_s);
  void start_wait(std::size_t agv, const Arc& arc, const struct Refusal& refusal);
  void end_wait(std::size_t agv);
  void end_stationary(std::size_t agv);
  void set_activity(std::size_t agv, AgvActivity activity);
  void close_state(std::size_t agv);
  void wake(std::size_t agv);
  void wake_all(const std::vector<std::size_t>& agvs);
  void detect_deadlock(std::size_t agv);
  // Drives the next node of a back-off; false when there is none or it is blocked.
  bool continue_back_off(std::size_t agv);
  void finish_pending(std::size_t agv);
  void begin_pending(std::size_t agv, Action action);
  NodeIndex choose_endpoint(std::size_t agv, const std::vector<NodeIndex>& candidates) const;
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
  RackStock stock_;
  mutable DistanceCache distances_;
  EventQueue<SimEvent> queue_;
  std::vector<NodeIndex> homes_;
  std::vector<NodeIndex> parks_;
  std::vector<std::optional<std::size_t>> park_claimer_;  // per node
  std::vector<NodeIndex> chargers_;
  std::vector<NodeIndex> repairs_;
  std::vector<std::size_t> fixed_agv_;   // per order: the paper's AGV
  std::vector<std::size_t> tasks_left_;  // per AGV (fixed dispatch): orders not yet finished
  std::vector<OrderState> order_state_;
  std::vector<std::size_t> waiting_;     // released orders nobody serves: priority, then age
  std::size_t outstanding_ = 0;          // orders not yet dispatched or refused
  std::size_t orders_finished_ = 0;      // completed or refused
  bool dispatch_scheduled_ = false;
  std::vector<std::optional<std::size_t>> charger_holder_;  // per chargers_ index
  std::deque<std::size_t> charger_queue_;
  std::vector<std::optional<std::size_t>> repair_holder_;  // per repairs_ index
  std::deque<std::size_t> repair_queue_;  // broken AGVs waiting at a park spot for a bay
  std::vector<BreakdownStream> failure_streams_;
  std::vector<AgvRuntime> agvs_;
  std::vector<SimulationObserver*> observers_;
  RunResult result_;
  std::optional<RunStatus> stop_;
};

}  // namespace agvsim
