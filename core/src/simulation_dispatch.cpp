// Dispatching, parking, batteries, charging and breakdowns (see simulation_engine.hpp).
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
      if (a.park_claim == kNoNode) claim_park(agv, nearest_free(agv, parks_, true));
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

NodeIndex SimulationEngine::nearest_free(std::size_t agv, const std::vector<NodeIndex>& candidates,
                                         bool parks) const {
  // Nearest by route; taken are spots other AGVs stand on or have claimed.
  const AgvRuntime& a = agvs_[agv];
  NodeIndex best = kNoNode;
  double best_d = kUnreachable;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const NodeIndex c = candidates[k];
    const auto holder = safety_.holder(c);
    if (holder && *holder != agv) continue;
    if (parks) {
      if (park_claimer_[c] && *park_claimer_[c] != agv) continue;
    } else if (charger_holder_[k] && *charger_holder_[k] != agv) {
      continue;
    }
    const double d = distances_.distance_m(a.node, c);
    if (d < best_d) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

double SimulationEngine::current_soc(std::size_t agv) const {
  const AgvRuntime& a = agvs_[agv];
  double soc_j = a.soc_j;
  const bool drawing = a.activity != AgvActivity::moving && a.activity != AgvActivity::charging &&
                       a.activity != AgvActivity::flat && !result_.agvs[agv].finished_s;
  if (drawing) soc_j -= energy_.stationary_j(now_s() - a.since_s);
  if (a.activity == AgvActivity::charging && a.charge) {
    const ChargeRecord& c = result_.charges[*a.charge];
    return soc_after_charging(config_.battery, c.soc_start, now_s() - *c.start_s);
  }
  return std::max(0.0, soc_j / config_.battery.capacity_j);
}

void SimulationEngine::send_to_charge(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (!a.charge) {
    ChargeRecord rec;
    rec.agv = agv;
    rec.requested_s = now_s();
    result_.charges.push_back(rec);
    a.charge = result_.charges.size() - 1;
  }
  claim_park(agv, kNoNode);
  const NodeIndex charger = nearest_free(agv, chargers_, false);
  if (charger == kNoNode) {
    // All busy: queue, and wait at a park spot (not in an aisle) meanwhile.
    if (!a.queued_for_charger) charger_queue_.push_back(agv);
    a.queued_for_charger = true;
    go_rest(agv, config_.idle == IdleRule::stay ? IdleRule::nearest_park : config_.idle);
  } else {
    const auto k = static_cast<std::size_t>(std::find(chargers_.begin(), chargers_.end(), charger) -
                                            chargers_.begin());
    charger_holder_[k] = agv;
    a.charger = charger;
    a.queued_for_charger = false;
    a.errand = Errand::charge;
    a.goal = charger;
    a.phase = TaskPhase::returning;
    result_.charges[*a.charge].charger = charger;
  }
  if (a.activity == AgvActivity::halted && !a.decide_scheduled && !a.move) at_node(agv);
  else start_errand(agv);
}

void SimulationEngine::offer_free_charger(NodeIndex charger) {
  static_cast<void>(charger);
  while (!charger_queue_.empty()) {
    const std::size_t next = charger_queue_.front();
    charger_queue_.pop_front();
    AgvRuntime& n = agvs_[next];
    if (!n.queued_for_charger) continue;
    n.queued_for_charger = false;
    if (n.flat || n.breakdown || n.failure_pending) continue;  // asks again once repaired
    send_to_charge(next);
    return;
  }
}

void SimulationEngine::begin_charging(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  set_activity(agv, AgvActivity::charging);
  a.since_s = now_s();
  const double soc = std::max(0.0, a.soc_j / config_.battery.capacity_j);
  ChargeRecord& rec = result_.charges[*a.charge];
  rec.start_s = now_s();
  rec.soc_start = soc;
  emit(TraceKind::charge_begin, agv, a.node, kNoNode, kNoAisle, soc);
  const double target = std::max(soc, config_.battery.target_soc);
  schedule(now_s() + charge_duration_s(config_.battery, soc, target), EventKind::charge_done, agv);
}

void SimulationEngine::on_charge_done(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  ChargeRecord& rec = result_.charges[*a.charge];
  const double soc = std::max(rec.soc_start, config_.battery.target_soc);
  a.soc_j = soc * config_.battery.capacity_j;
  a.flat = false;
  rec.end_s = now_s();
  rec.soc_end = soc;
  a.charge.reset();
  ++result_.agvs[agv].charges;
  emit(TraceKind::charge_end, agv, a.node, kNoNode, kNoAisle, soc);
  const NodeIndex charger = a.charger;
  const auto k = static_cast<std::size_t>(std::find(chargers_.begin(), chargers_.end(), charger) -
                                          chargers_.begin());
  charger_holder_[k].reset();
  a.charger = kNoNode;
  set_activity(agv, AgvActivity::halted);
  a.since_s = now_s();
  // Off the charger, so the next AGV can use it: staying there would block it.
  go_rest(agv, config_.idle == IdleRule::stay ? IdleRule::nearest_park : config_.idle);
  offer_free_charger(charger);
  if (!waiting_.empty()) request_dispatch();
  at_node(agv);
}

void SimulationEngine::on_failure(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.flat || result_.agvs[agv].finished_s) return;  // switched off: nothing to fail
  if (a.activity == AgvActivity::moving || a.activity == AgvActivity::servicing ||
      a.activity == AgvActivity::charging) {
    a.failure_pending = true;  // stops once the move, the loading or the charge is over
    return;
  }
  if (a.activity == AgvActivity::waiting) end_wait(agv);
  break_down(agv);
}

void SimulationEngine::break_down(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  a.failure_pending = false;
  drop_plans(agv);
  finish_pending(agv);
  end_stationary(agv);
  set_activity(agv, AgvActivity::broken);
  a.since_s = now_s();
  BreakdownRecord rec;
  rec.agv = agv;
  rec.time_s = now_s();
  rec.node = a.node;
  result_.breakdowns.push_back(rec);
  a.breakdown = result_.breakdowns.size() - 1;
  ++result_.agvs[agv].breakdowns;
  emit(TraceKind::breakdown, agv, a.node);
  schedule(now_s() + config_.breakdowns.response_s, EventKind::technician_done, agv);
}

void SimulationEngine::on_technician_done(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (repairs_.empty()) {  // no repair centre to drive to: repaired where it stands
    schedule(now_s() + config_.breakdowns.repair_s, EventKind::repair_done, agv);
    return;
  }
  end_stationary(agv);
  NodeIndex best = kNoNode;
  double best_d = kUnreachable;
  for (std::size_t k = 0; k < repairs_.size(); ++k) {
    const double d = distances_.distance_m(a.node, repairs_[k]);
    if (!repair_holder_[k] && d < best_d) {
      best = repairs_[k];
      best_d = d;
    }
  }
  if (best == kNoNode) {
    // Every repair bay is taken: wait at a park spot, not in an aisle.
    repair_queue_.push_back(agv);
    const TaskPhase phase = a.phase;  // an order it carries stays its order
    go_rest(agv, IdleRule::nearest_park);
    if (a.task) a.phase = phase;
  } else {
    const auto k = static_cast<std::size_t>(std::find(repairs_.begin(), repairs_.end(), best) - repairs_.begin());
    repair_holder_[k] = agv;
    a.errand = Errand::repair;
    a.goal = best;
    result_.breakdowns[*a.breakdown].repair_node = best;
  }
  set_activity(agv, AgvActivity::halted);
  a.since_s = now_s();
  at_node(agv);
}

void SimulationEngine::on_repair_done(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  result_.breakdowns[*a.breakdown].repaired_s = now_s();
  a.breakdown.reset();
  const auto bay = std::find(repairs_.begin(), repairs_.end(), a.node);
  if (bay != repairs_.end() && repair_holder_[static_cast<std::size_t>(bay - repairs_.begin())] == agv) {
    repair_holder_[static_cast<std::size_t>(bay - repairs_.begin())].reset();
    if (!repair_queue_.empty()) {
      const std::size_t next = repair_queue_.front();
      repair_queue_.pop_front();
      repair_holder_[static_cast<std::size_t>(bay - repairs_.begin())] = next;
      AgvRuntime& n = agvs_[next];
      claim_park(next, kNoNode);
      n.errand = Errand::repair;
      n.goal = a.node;
      result_.breakdowns[*n.breakdown].repair_node = a.node;
      start_errand(next);
    }
  }
  emit(TraceKind::repaired, agv, a.node);
  schedule(now_s() + failure_streams_[agv].next_gap_s(config_.breakdowns.mtbf_s), EventKind::failure, agv);
  set_activity(agv, AgvActivity::halted);
  a.since_s = now_s();
  resume_after_repair(agv);
}

void SimulationEngine::resume_after_repair(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.task) {
    const TaskRecord& rec = result_.tasks[*a.task];
    a.errand = Errand::order;
    a.goal = a.phase == TaskPhase::to_load ? rec.load_node : rec.unload_node;
  } else if (a.charger != kNoNode) {
    a.errand = Errand::charge;
    a.goal = a.charger;
  } else if (a.charge && !a.queued_for_charger) {
    send_to_charge(agv);  // asked for a charger before it broke down
    return;
  } else {
    go_rest(agv, config_.idle == IdleRule::stay ? IdleRule::nearest_park : config_.idle);
  }
  at_node(agv);
}

void SimulationEngine::drop_plans(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.deadlock) result_.deadlocks[*a.deadlock].resolved_s = now_s();
  a.deadlock.reset();
  a.refuge_path.clear();
}

void SimulationEngine::go_flat(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  drop_plans(agv);
  if (a.charger != kNoNode) {  // it never got there: the charger is free for the next
    const NodeIndex charger = a.charger;
    const auto k = static_cast<std::size_t>(std::find(chargers_.begin(), chargers_.end(), charger) -
                                            chargers_.begin());
    charger_holder_[k].reset();
    a.charger = kNoNode;
    offer_free_charger(charger);
  }
  finish_pending(agv);
  end_stationary(agv);
  set_activity(agv, AgvActivity::flat);
  a.since_s = now_s();
  a.queued_for_charger = false;
  FlatBatteryRecord rec;
  rec.agv = agv;
  rec.time_s = now_s();
  rec.node = a.node;
  rec.order = a.task;
  result_.flat_batteries.push_back(rec);
  emit(TraceKind::flat_battery, agv, a.node);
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

void SimulationEngine::on_sample() {
  FleetSample sample;
  sample.time_s = now_s();
  sample.soc.reserve(agvs_.size());
  for (std::size_t i = 0; i < agvs_.size(); ++i) sample.soc.push_back(current_soc(i));
  sample.charger_queue = charger_queue_.size();
  sample.chargers_busy = static_cast<std::size_t>(
      std::count_if(charger_holder_.begin(), charger_holder_.end(), [](const auto& h) { return h.has_value(); }));
  result_.samples.push_back(std::move(sample));
  const RunProgress progress{now_s(), end_time_s(), orders_finished_, tasks_.size()};
  for (auto* o : observers_) o->on_progress(progress);
  // Parked AGVs drain without an event of their own: look at them here.
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    AgvRuntime& a = agvs_[i];
    if (a.activity != AgvActivity::idle || result_.agvs[i].finished_s) continue;
    if (current_soc(i) <= 0.0) {
      end_stationary(i);
      go_flat(i);
    } else if (!a.queued_for_charger && current_soc(i) < config_.battery.low_soc) {
      send_to_charge(i);
    }
  }
  schedule(now_s() + config_.sample_interval_s, EventKind::sample, 0);
}

}  // namespace agvsim
