// Batteries, chargers and the periodic fleet sample (see simulation_engine.hpp
// and docs/shifts.md).
#include "simulation_engine.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {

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
  const NodeIndex charger = nearest_free_charger(agv);
  if (charger == kNoNode) {
    // All busy: queue, and wait at a park spot (not in an aisle) meanwhile.
    if (!a.queued_for_charger) charger_queue_.push_back(agv);
    a.queued_for_charger = true;
    go_rest(agv, config_.idle == IdleRule::stay ? IdleRule::nearest_park : config_.idle);
  } else {
    const auto k = index_of(chargers_, charger);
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

void SimulationEngine::offer_free_charger() {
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
  charger_holder_[index_of(chargers_, a.charger)].reset();
  a.charger = kNoNode;
  set_activity(agv, AgvActivity::halted);
  a.since_s = now_s();
  // Off the charger, so the next AGV can use it: staying there would block it.
  go_rest(agv, config_.idle == IdleRule::stay ? IdleRule::nearest_park : config_.idle);
  offer_free_charger();
  if (!waiting_.empty()) request_dispatch();
  at_node(agv);
}

void SimulationEngine::go_flat(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  drop_plans(agv);
  if (a.charger != kNoNode) {  // it never got there: the charger is free for the next
    charger_holder_[index_of(chargers_, a.charger)].reset();
    a.charger = kNoNode;
    offer_free_charger();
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
