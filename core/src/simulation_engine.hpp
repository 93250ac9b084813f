// Private to core: the state and event handlers behind Simulation.
#pragma once

#include "agvsim/core/event_queue.hpp"
#include "agvsim/core/safety_layer.hpp"
#include "agvsim/core/simulation.hpp"

#include <chrono>
#include <deque>
#include <optional>

namespace agvsim {

enum class EventKind : std::uint8_t { clear_origin, arrive, service_done, turn_done, release, decide };

struct SimEvent {
  EventKind kind;
  std::uint32_t agv;
  std::uint32_t value;  // node for clear_origin, task for release
};

struct AgvRuntime {
  NodeIndex node = kNoNode;
  double heading_rad = 0.0;
  AgvActivity activity = AgvActivity::idle;
  TaskPhase phase = TaskPhase::idle;
  std::deque<std::size_t> queue;  // released tasks not started yet
  std::optional<std::size_t> task;
  NodeIndex goal = kNoNode;
  double payload_kg = 0.0;
  double since_s = 0.0;  // start of the current stationary spell
  // The move in progress.
  std::optional<Maneuver> move;
  NodeIndex move_from = kNoNode;
  double move_speed_mps = 0.0;
  std::deque<NodeIndex> refuge_path;  // backing off a deadlock: nodes still to drive
  std::optional<std::size_t> deadlock;  // record to close when the back-off ends
  // Waiting for the safety layer.
  std::optional<std::size_t> waiting_for;  // blocker AGV
  std::optional<std::size_t> open_conflict;
  bool decide_scheduled = false;
  std::optional<std::size_t> last_conflict;  // refused in this decision round
  // The transition the policy will observe at the next decision point.
  std::optional<Transition> pending;
  double pending_energy_start_j = 0.0;
  double pending_start_s = 0.0;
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

 private:
  // Event handlers.
  void on_release(std::size_t task);
  void on_decide(std::size_t agv);
  void on_turn_done(std::size_t agv);
  void on_clear_origin(std::size_t agv, NodeIndex node);
  void on_arrive(std::size_t agv);
  void on_service_done(std::size_t agv);

  // Steps of an AGV's life.
  void start_next_task(std::size_t agv);
  void at_node(std::size_t agv);
  void decide(std::size_t agv, NodeIndex refused_to);
  void begin_maneuver(std::size_t agv, const Maneuver& m);
  void depart(std::size_t agv);
  void halt(std::size_t agv, double until_s);
  void start_wait(std::size_t agv, const Arc& arc, const struct Refusal& refusal);
  void end_stationary(std::size_t agv);
  void wake(std::size_t agv);
  void wake_all(const std::vector<std::size_t>& agvs);
  void detect_deadlock(std::size_t agv);
  // Drives the next node of a back-off; false when there is none or it is blocked.
  bool continue_back_off(std::size_t agv);
  void finish_pending(std::size_t agv);
  void begin_pending(std::size_t agv, Action action);
  NodeIndex choose_endpoint(std::size_t agv, const std::vector<NodeIndex>& candidates) const;
  ConflictKind classify(std::size_t agv, const Arc& arc, const struct Refusal& refusal) const;

  void add_energy(std::size_t agv, double energy_j);
  void emit(TraceKind kind, std::size_t agv, NodeIndex node, NodeIndex to = kNoNode,
            AisleIndex aisle = kNoAisle, double value = 0.0);
  void schedule(double time_s, EventKind kind, std::size_t agv, std::uint32_t value = 0);
  bool all_done() const;

  const Layout* layout_;
  std::vector<Task> tasks_;
  SimulationConfig config_;
  RoutingPolicy* policy_;
  std::unique_ptr<DeadlockResolver> resolver_;
  std::unique_ptr<Dispatcher> dispatcher_;
  EnergyModel energy_;
  SafetyLayer safety_;
  EventQueue<SimEvent> queue_;
  std::vector<NodeIndex> homes_;
  std::vector<std::size_t> task_agv_;
  std::vector<std::size_t> tasks_left_;  // per AGV: tasks not yet completed
  std::vector<AgvRuntime> agvs_;
  std::vector<SimulationObserver*> observers_;
  RunResult result_;
  std::optional<RunStatus> stop_;
};

}  // namespace agvsim
