// Dispatching, idle AGVs and parking (see simulation_engine.hpp and docs/shifts.md).
#include "simulation_engine.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace agvsim {

// Trip costs from the engine's distance cache (metres) and turn-aware energy
// cache (joules), at cruise speed (the dispatcher compares trips; it does not
// predict their conflicts).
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
  // One reverse search from the pickup that stops at the nearest free AGV
  // (distance_cache.hpp), instead of a distance table per pickup.
  std::optional<std::size_t> nearest_vehicle(const DispatchOrder& o, std::span<const DispatchVehicle> idle,
                                             const std::vector<bool>& taken) const override {
    std::vector<RankedNode> free;
    std::vector<std::size_t> index;  // into idle
    for (std::size_t i = 0; i < idle.size(); ++i) {
      if (taken[i]) continue;
      free.push_back({idle[i].node, idle[i].agv});
      index.push_back(i);
    }
    const std::optional<std::size_t> nearest = e_->distances_.nearest(e_->tasks_[o.order].load_nodes, free);
    if (!nearest) return std::nullopt;
    return index[*nearest];
  }
  // With the turns: the engine's first maneuver from the AGV's heading, then
  // the turn-aware route (dispatch_trip_energy.hpp).
  double empty_trip_j(const DispatchVehicle& v, const DispatchOrder& o) const override {
    double best = kUnreachableCost;
    for (NodeIndex c : e_->tasks_[o.order].load_nodes) {
      const double j = e_->trip_energy_.trip_j(v.node, v.heading_rad, c, 0.0);
      if (std::isfinite(j)) best = std::min(best, j);
    }
    return best;
  }
  // From whatever heading the AGV arrives with (no first turn).
  double loaded_trip_j(const DispatchOrder& o) const override {
    const Task& task = e_->tasks_[o.order];
    const double payload = task.payload_kg.value_or(e_->config_.energy.default_payload_kg);
    double best = kUnreachableCost;
    for (NodeIndex p : task.load_nodes) {
      for (NodeIndex q : task.unload_nodes) {
        const double j = e_->trip_energy_.trip_j(p, std::nullopt, q, payload);
        if (std::isfinite(j)) best = std::min(best, j);
      }
    }
    return best;
  }
  // Standing while loading and unloading, and while the AGVs already bound
  // for the order's drop-off node unload before it (one unloading each):
  // the waiting that can be told now. Refused moves, bay admission and
  // conflicts on the way are not predicted.
  double expected_wait_j(const DispatchOrder& o) const override {
    const Task& task = e_->tasks_[o.order];
    const MotionConfig& m = e_->config_.motion;
    double standing_s = m.load_duration_s + m.unload_duration_s;
    if (task.unload_nodes.size() == 1) {
      const NodeIndex drop = task.unload_nodes.front();
      for (const AgvRuntime& a : e_->agvs_) {
        const bool bound_there = a.work.task && e_->tasks_[*a.work.task].unload_nodes.size() == 1 &&
                                 e_->tasks_[*a.work.task].unload_nodes.front() == drop;
        if (bound_there) standing_s += m.unload_duration_s;
      }
    }
    return e_->energy_.stationary_j(standing_s);
  }

 private:
  const SimulationEngine* e_;
};

void SimulationEngine::claim_park(std::size_t agv, NodeIndex park) {
  AgvRuntime& a = agvs_[agv];
  if (a.work.park_claim != kNoNode) parks_.release(a.work.park_claim);
  a.work.park_claim = park;
  if (park != kNoNode) parks_.claim(park, agv);
}

void SimulationEngine::request_dispatch() {
  if (dispatch_scheduled_) return;
  dispatch_scheduled_ = true;
  schedule(now_s(), EventKind::dispatch, 0);
}

bool SimulationEngine::available(std::size_t agv) const {
  const AgvRuntime& a = agvs_[agv];
  if (a.work.task || a.power.flat || a.faults.out_of_service() || a.power.queued_for_charger) return false;
  if (a.work.errand == Errand::charge || a.work.errand == Errand::repair) return false;
  if (a.motion.backing_off()) return false;
  if (a.status.activity != AgvActivity::idle && a.status.activity != AgvActivity::halted &&
      a.status.activity != AgvActivity::waiting) {
    return false;
  }
  return current_soc(agv) >= config_.battery.low_soc;
}

void SimulationEngine::on_dispatch() {
  dispatch_scheduled_ = false;
  if (waiting_.empty()) return;
  std::vector<DispatchVehicle> idle;
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    if (available(i)) idle.push_back({i, agvs_[i].motion.node, agvs_[i].motion.heading_rad});
  }
  if (idle.empty()) return;
  std::vector<DispatchOrder> orders;
  orders.reserve(waiting_.size());
  for (std::size_t t : admissible_orders()) {
    orders.push_back({t, tasks_[t].release_s, tasks_[t].priority, fixed_agv_[t]});
  }
  if (orders.empty()) return;
  const EngineDispatchCosts costs(*this);
  for (const Assignment& as : dispatcher_->assign(now_s(), orders, idle, costs)) {
    assert(available(as.agv) && order_state_[as.order] == OrderState::waiting);
    assign_order(as.agv, as.order);
  }
}

bool SimulationEngine::is_bay(NodeIndex n) const {
  const CulDeSac* sac = cul_de_sacs_.containing(n);
  return sac && sac->nodes.size() == 1;
}

std::vector<std::size_t> SimulationEngine::admissible_orders() {
  const std::size_t cap = config_.max_agvs_per_bay;
  if (cap == 0 || dispatcher_->uses_fixed_agv()) return waiting_;
  bay_demand_.assign(layout_->node_count(), 0);
  for (const AgvRuntime& a : agvs_) {
    if (a.work.goal != kNoNode && is_bay(a.work.goal)) ++bay_demand_[a.work.goal];
    if (a.work.task && a.work.phase == TaskPhase::to_load) {
      const auto& unloads = tasks_[*a.work.task].unload_nodes;
      if (unloads.size() == 1 && is_bay(unloads.front())) ++bay_demand_[unloads.front()];
    }
  }
  // The least loaded endpoint of a set, or kNoNode when every one is a full bay.
  const auto open_endpoint = [&](const std::vector<NodeIndex>& candidates) {
    NodeIndex best = kNoNode;
    for (NodeIndex c : candidates) {
      if (!is_bay(c)) return c;
      if (bay_demand_[c] < cap && (best == kNoNode || bay_demand_[c] < bay_demand_[best])) best = c;
    }
    return best;
  };
  std::vector<std::size_t> admissible;
  for (std::size_t t : waiting_) {
    const NodeIndex load = open_endpoint(tasks_[t].load_nodes);
    const NodeIndex unload = load == kNoNode ? kNoNode : open_endpoint(tasks_[t].unload_nodes);
    if (unload == kNoNode) continue;
    // Counted as if dispatched now, so one round does not overfill a bay.
    if (is_bay(load)) ++bay_demand_[load];
    if (is_bay(unload)) ++bay_demand_[unload];
    admissible.push_back(t);
  }
  return admissible;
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
    case IdleRule::home: a.work.goal = homes_[agv]; break;
    case IdleRule::nearest_park:
      if (a.work.park_claim == kNoNode) claim_park(agv, nearest_free_park(agv));
      a.work.goal = a.work.park_claim;
      break;
    case IdleRule::stay: a.work.goal = kNoNode; break;
  }
  a.work.errand = a.work.goal == kNoNode ? Errand::none : Errand::park;
  a.work.phase = a.work.goal == kNoNode ? TaskPhase::idle : TaskPhase::returning;
}

void SimulationEngine::start_errand(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  switch (a.status.activity) {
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
  end_stationary(agv);  // the spell so far belongs to the errand that ends here
  const bool parked = a.work.errand == Errand::park;
  a.work.errand = Errand::none;
  a.work.phase = TaskPhase::idle;
  a.work.goal = kNoNode;
  set_activity(agv, AgvActivity::idle);
  a.status.since_s = now_s();
  if (parked) emit(TraceKind::park, agv, a.motion.node);
  if (!a.power.queued_for_charger && current_soc(agv) < config_.battery.low_soc) {
    send_to_charge(agv);
    return;
  }
  if (no_more_work(agv) && !config_.charge_parked_after_last_task && !a.power.queued_for_charger) {
    result_.agvs[agv].finished_s = now_s();
  }
  // An AGV that began waiting for this one while it was busy was not
  // nudged then (start_wait nudges idle blockers only) and nobody would wake
  // it: now that this one rests in its way, it makes room.
  const bool in_the_way = std::any_of(agvs_.begin(), agvs_.end(), [&](const AgvRuntime& o) {
    return o.status.activity == AgvActivity::waiting && o.wait.waiting_for == agv;
  });
  if (in_the_way) nudge_if_idle(agv);
  if (!waiting_.empty()) request_dispatch();
}

namespace {
// Spot k of `pool` is free for `agv`: no other AGV holds it or stands on it.
bool free_for(const SpotPool& pool, std::size_t k, std::size_t agv, const SafetyLayer& safety) {
  const auto standing = safety.holder(pool.spots()[k]);
  return (!standing || *standing == agv) && pool.free_for(k, agv);
}
}  // namespace

NodeIndex SimulationEngine::nearest_free_park(std::size_t agv) const {
  return parks_.nearest([&](NodeIndex n) { return route_m(agv, n); },
                        [&](std::size_t k) { return free_for(parks_, k, agv, safety_); });
}

NodeIndex SimulationEngine::nearest_free_charger(std::size_t agv) const {
  // Unlike a park spot, a charger nobody holds is free even while the AGV
  // charged there last still stands on it: it is about to leave (the charger
  // is offered to the queue as its charge ends, before it has pulled out).
  // Only a flat AGV on it takes it for good.
  return chargers_.nearest([&](NodeIndex n) { return route_m(agv, n); }, [&](std::size_t k) {
    return chargers_.free_for(k, agv) && !flat_at(chargers_.spots()[k]);
  });
}

bool SimulationEngine::flat_at(NodeIndex node) const {
  const auto standing = safety_.holder(node);
  return standing && agvs_[*standing].power.flat;
}

void SimulationEngine::nudge_if_idle(std::size_t agv) {
  // An AGV with nothing to do that stands in the way moves to a park spot.
  AgvRuntime& a = agvs_[agv];
  if (a.status.activity != AgvActivity::idle || a.work.errand != Errand::none || a.work.task) return;
  go_rest(agv, IdleRule::nearest_park);
  if (a.work.goal == kNoNode || a.work.goal == a.motion.node) {
    a.work.goal = kNoNode;
    a.work.errand = Errand::none;
    a.work.phase = TaskPhase::idle;
    return;
  }
  start_errand(agv);
}

}  // namespace agvsim
