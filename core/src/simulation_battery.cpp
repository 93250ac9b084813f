// Batteries, chargers and the periodic fleet sample (see simulation_engine.hpp
// and docs/shifts.md).
#include "simulation_engine.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {

double SimulationEngine::current_soc(std::size_t agv) const {
  const AgvRuntime& a = agvs_[agv];
  double soc_j = a.power.soc_j;
  const AgvActivity activity = a.status.activity;
  const bool drawing = activity != AgvActivity::moving && activity != AgvActivity::charging &&
                       activity != AgvActivity::flat && !result_.agvs[agv].finished_s;
  if (drawing) soc_j -= energy_.stationary_j(now_s() - a.status.since_s);
  if (a.status.activity == AgvActivity::charging && a.power.charge) {
    const ChargeRecord& c = result_.charges[*a.power.charge];
    return soc_after_charging(config_.battery, c.soc_start, now_s() - *c.start_s);
  }
  return std::max(0.0, soc_j / config_.battery.capacity_j);
}

void SimulationEngine::send_to_charge(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (!a.power.charge) {
    ChargeRecord rec;
    rec.agv = agv;
    rec.requested_s = now_s();
    result_.charges.push_back(rec);
    a.power.charge = result_.charges.size() - 1;
  }
  claim_park(agv, kNoNode);
  const NodeIndex charger = nearest_free_charger(agv);
  if (charger == kNoNode) {
    // All busy: queue, and wait at a park spot (not in an aisle) meanwhile.
    if (!a.power.queued_for_charger) chargers_.enqueue(agv);
    a.power.queued_for_charger = true;
    go_rest(agv, config_.idle == IdleRule::stay ? IdleRule::nearest_park : config_.idle);
  } else {
    chargers_.claim(charger, agv);
    a.power.charger = charger;
    a.power.queued_for_charger = false;
    a.work.errand = Errand::charge;
    a.work.goal = charger;
    a.work.phase = TaskPhase::returning;
    result_.charges[*a.power.charge].charger = charger;
  }
  if (a.status.activity == AgvActivity::halted && !a.wait.decide_scheduled && !a.motion.move) at_node(agv);
  else start_errand(agv);
}

void SimulationEngine::offer_free_charger() {
  // Entries of AGVs that stopped waiting (got a charger meanwhile, or went flat) are dropped here.
  while (const auto queued = chargers_.dequeue()) {
    const std::size_t next = *queued;
    AgvRuntime& n = agvs_[next];
    if (!n.power.queued_for_charger) continue;
    n.power.queued_for_charger = false;
    if (n.power.flat || n.faults.out_of_service()) continue;  // asks again once repaired
    send_to_charge(next);
    return;
  }
}

void SimulationEngine::begin_charging(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  set_activity(agv, AgvActivity::charging);
  a.status.since_s = now_s();
  const double soc = std::max(0.0, a.power.soc_j / config_.battery.capacity_j);
  ChargeRecord& rec = result_.charges[*a.power.charge];
  rec.start_s = now_s();
  rec.soc_start = soc;
  emit(TraceKind::charge_begin, agv, a.motion.node, kNoNode, kNoAisle, soc);
  const double target = std::max(soc, config_.battery.target_soc);
  schedule(now_s() + charge_duration_s(config_.battery, soc, target), EventKind::charge_done, agv);
}

void SimulationEngine::on_charge_done(std::size_t agv) {
  note_progress();
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  ChargeRecord& rec = result_.charges[*a.power.charge];
  const double soc = std::max(rec.soc_start, config_.battery.target_soc);
  a.power.soc_j = soc * config_.battery.capacity_j;
  a.power.flat = false;
  rec.end_s = now_s();
  rec.soc_end = soc;
  a.power.charge.reset();
  ++result_.agvs[agv].charges;
  emit(TraceKind::charge_end, agv, a.motion.node, kNoNode, kNoAisle, soc);
  chargers_.release(a.power.charger);
  a.power.charger = kNoNode;
  set_activity(agv, AgvActivity::halted);
  a.status.since_s = now_s();
  // Off the charger, so the next AGV can use it: staying there would block it.
  go_rest(agv, config_.idle == IdleRule::stay ? IdleRule::nearest_park : config_.idle);
  offer_free_charger();
  if (!waiting_.empty()) request_dispatch();
  at_node(agv);
}

void SimulationEngine::go_flat(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  drop_plans(agv);
  if (a.power.charger != kNoNode) {  // it never got there: the charger is free for the next
    chargers_.release(a.power.charger);
    a.power.charger = kNoNode;
    offer_free_charger();
  }
  if (a.work.errand == Errand::repair && repairs_.holder(a.work.goal) == agv) {  // likewise a repair bay
    const NodeIndex bay = a.work.goal;
    repairs_.release(bay);
    a.work.errand = Errand::none;
    a.work.goal = kNoNode;
    offer_free_repair_bay(bay);
  }
  finish_pending(agv);
  end_stationary(agv);
  set_activity(agv, AgvActivity::flat);
  a.status.since_s = now_s();
  a.power.queued_for_charger = false;
  FlatBatteryRecord rec;
  rec.agv = agv;
  rec.time_s = now_s();
  rec.node = a.motion.node;
  rec.order = a.work.task;
  result_.flat_batteries.push_back(rec);
  emit(TraceKind::flat_battery, agv, a.motion.node);
  // Those waiting for its node would wait for good: let them decide again
  // (and the planners route around it).
  wake_all(safety_.take_node_waiters(a.motion.node));
}

// The AGVs on_sample looks at: parked (idle, not switched off) and not
// queued for a charger yet.
bool SimulationEngine::sample_would_act() const {
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    const AgvRuntime& a = agvs_[i];
    if (a.status.activity != AgvActivity::idle || result_.agvs[i].finished_s || a.power.queued_for_charger) continue;
    if (current_soc(i) < config_.battery.low_soc) return true;
  }
  return false;
}

void SimulationEngine::on_sample() {
  FleetSample sample;
  sample.time_s = now_s();
  sample.soc.reserve(agvs_.size());
  for (std::size_t i = 0; i < agvs_.size(); ++i) sample.soc.push_back(current_soc(i));
  sample.charger_queue = chargers_.queue_length();
  sample.chargers_busy = chargers_.held_count();
  result_.samples.push_back(std::move(sample));
  const RunProgress progress{now_s(), end_time_s(), orders_finished_, tasks_.size()};
  for (auto* o : observers_) o->on_progress(progress);
  // Parked AGVs drain without an event of their own: look at them here.
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    AgvRuntime& a = agvs_[i];
    if (a.status.activity != AgvActivity::idle || result_.agvs[i].finished_s) continue;
    if (current_soc(i) <= 0.0) {
      end_stationary(i);
      go_flat(i);
    } else if (!a.power.queued_for_charger && current_soc(i) < config_.battery.low_soc) {
      send_to_charge(i);
    }
  }
  check_progress();
  schedule(now_s() + config_.sample_interval_s, EventKind::sample, 0);
}

}  // namespace agvsim
