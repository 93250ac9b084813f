// Breakdowns: failure, the technician, the drive to a repair bay (or a park
// spot to wait for one), repair, and resuming the order (docs/shifts.md).
#include "simulation_engine.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {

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
  // A bay is claimed for the AGV driving to it, so an unclaimed bay is free
  // even while the AGV repaired there last is still pulling out.
  const NodeIndex best = nearest_by_route(agv, repairs_, [&](std::size_t k) { return !repair_holder_[k]; });
  if (best == kNoNode) {
    // Every repair bay is taken: wait at a park spot, not in an aisle.
    repair_queue_.push_back(agv);
    const TaskPhase phase = a.phase;  // an order it carries stays its order
    go_rest(agv, IdleRule::nearest_park);
    if (a.task) a.phase = phase;
  } else {
    const auto k = index_of(repairs_, best);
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

}  // namespace agvsim
