// Dispatching, idle AGVs and parking (see simulation_engine.hpp and docs/shifts.md).
#include "simulation_engine.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace agvsim {

// Trip costs from the engine's distance cache and energy model, at cruise
// speed (the dispatcher compares trips; it does not predict their conflicts).
class EngineDispatchCosts final : public DispatchCosts {
 public:
  explicit EngineDispatchCosts(const SimulationEngine& engine) : e_(&engine) {}

  double empty_trip_m(const DispatchVehicle& v, const DispatchOrder& o) const override {
    double best = kUnreachableCost;
    for (NodeIndex c : e_->tasks_[o.order].load_nodes) {
      const double d = e_->distances_.distance_m(v.node, c);
      if (std::isfinite(d)) best = std::min(best, d);
    }
    return best;
  }
  double empty_trip_j(const DispatchVehicle& v, const DispatchOrder& o) const override {
    const double d = empty_trip_m(v, o);
    return d >= kUnreachableCost ? kUnreachableCost : trip_j(d, 0.0);
  }
  double loaded_trip_j(const DispatchOrder& o) const override {
    const Task& task = e_->tasks_[o.order];
    double best = kUnreachableCost;
    for (NodeIndex p : task.load_nodes) {
      for (NodeIndex q : task.unload_nodes) {
        const double d = e_->distances_.distance_m(p, q);
        if (std::isfinite(d)) best = std::min(best, d);
      }
    }
    const double payload = task.payload_kg.value_or(e_->config_.energy.default_payload_kg);
    return best >= kUnreachableCost ? kUnreachableCost : trip_j(best, payload);
  }

 private:
  double trip_j(double length_m, double payload_kg) const {
    const MotionConfig& m = e_->config_.motion;
    return e_->energy_.drive_j(length_m, m.max_speed_mps, payload_kg, m.acceleration_mps2 > 0.0);
  }
  const SimulationEngine* e_;
};

void SimulationEngine::claim_park(std::size_t agv, NodeIndex park) {
  AgvRuntime& a = agvs_[agv];
  if (a.park_claim != kNoNode) park_claimer_[a.park_claim].reset();
  a.park_claim = park;
  if (park != kNoNode) park_claimer_[park] = agv;
}

void SimulationEngine::request_dispatch() {
  if (dispatch_scheduled_) return;
  dispatch_scheduled_ = true;
  schedule(now_s(), EventKind::dispatch, 0);
}

bool SimulationEngine::available(std::size_t agv) const {
  const AgvRuntime& a = agvs_[agv];
  if (a.task || a.flat || a.failure_pending || a.breakdown || a.queued_for_charger) return false;
  if (a.errand == Errand::charge || a.errand == Errand::repair || !a.refuge_path.empty()) return false;
  if (a.activity != AgvActivity::idle && a.activity != AgvActivity::halted &&
      a.activity != AgvActivity::waiting) {
    return false;
  }
  return current_soc(agv) >= config_.battery.low_soc;
}

void SimulationEngine::on_dispatch() {
  dispatch_scheduled_ = false;
  if (waiting_.empty()) return;
  std::vector<DispatchVehicle> idle;
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    if (available(i)) idle.push_back({i, agvs_[i].node});
  }
  if (idle.empty()) return;
  std::vector<DispatchOrder> orders;
  orders.reserve(waiting_.size());
  for (std::size_t t : waiting_) {
    orders.push_back({t, tasks_[t].release_s, tasks_[t].priority, fixed_agv_[t]});
  }
  const EngineDispatchCosts costs(*this);
  for (const Assignment& as : dispatcher_->assign(now_s(), orders, idle, costs)) {
    assert(available(as.agv) && order_state_[as.order] == OrderState::waiting);
    assign_order(as.agv, as.order);
  }
}

void SimulationEngine::after_order(std::size_t agv) {
  if (current_soc(agv) < config_.battery.low_soc) {
    send_to_charge(agv);
    return;
  }
  go_rest(agv, config_.idle);
  at_node(agv);
}

void SimulationEngine::go_rest(std::size_t agv, IdleRule rule) {
  AgvRuntime& a = agvs_[agv];
  switch (rule) {
    case IdleRule::home: a.goal = homes_[agv]; break;
    case IdleRule::nearest_park:
      if (a.park_claim == kNoNode) claim_park(agv, nearest_free_park(agv));
      a.goal = a.park_claim;
      break;
    case IdleRule::stay: a.goal = kNoNode; break;
  }
  a.errand = a.goal == kNoNode ? Errand::none : Errand::park;
  a.phase = a.goal == kNoNode ? TaskPhase::idle : TaskPhase::returning;
}

void SimulationEngine::start_errand(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  switch (a.activity) {
    case AgvActivity::idle:
      end_stationary(agv);
      set_activity(agv, AgvActivity::halted);
      result_.agvs[agv].finished_s.reset();
      at_node(agv);
      break;
    case AgvActivity::waiting: wake(agv); break;  // decides again with the new goal
    case AgvActivity::broken:  // waiting for a repair bay at a park spot
      end_stationary(agv);
      set_activity(agv, AgvActivity::halted);
      at_node(agv);
      break;
    default: break;  // moving or halted: decides at its next decision point
  }
}

void SimulationEngine::become_idle(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const bool parked = a.errand == Errand::park;
  a.errand = Errand::none;
  a.phase = TaskPhase::idle;
  a.goal = kNoNode;
  set_activity(agv, AgvActivity::idle);
  a.since_s = now_s();
  if (parked) emit(TraceKind::park, agv, a.node);
  if (!a.queued_for_charger && current_soc(agv) < config_.battery.low_soc) {
    send_to_charge(agv);
    return;
  }
  if (no_more_work(agv) && !config_.charge_parked_after_last_task && !a.queued_for_charger) {
    result_.agvs[agv].finished_s = now_s();
  }
  if (!waiting_.empty()) request_dispatch();
}

NodeIndex SimulationEngine::nearest_free_park(std::size_t agv) const {
  return nearest_by_route(agv, parks_, [&](std::size_t k) {
    const NodeIndex c = parks_[k];
    const auto holder = safety_.holder(c);
    return (!holder || *holder == agv) && (!park_claimer_[c] || *park_claimer_[c] == agv);
  });
}

NodeIndex SimulationEngine::nearest_free_charger(std::size_t agv) const {
  return nearest_by_route(agv, chargers_, [&](std::size_t k) {
    const auto holder = safety_.holder(chargers_[k]);
    return (!holder || *holder == agv) && (!charger_holder_[k] || *charger_holder_[k] == agv);
  });
}

void SimulationEngine::nudge_if_idle(std::size_t agv) {
  // An AGV with nothing to do that stands in the way moves to a park spot.
  AgvRuntime& a = agvs_[agv];
  if (a.activity != AgvActivity::idle || a.errand != Errand::none || a.task) return;
  go_rest(agv, IdleRule::nearest_park);
  if (a.goal == kNoNode || a.goal == a.node) {
    a.goal = kNoNode;
    a.errand = Errand::none;
    a.phase = TaskPhase::idle;
    return;
  }
  start_errand(agv);
}

}  // namespace agvsim
