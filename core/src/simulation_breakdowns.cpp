// Breakdowns: failure, the technician, the drive to a repair bay (or a park
// spot to wait for one), repair, and resuming the order (docs/shifts.md).
#include "simulation_engine.hpp"

#include <algorithm>
#include <cassert>

namespace agvsim {

void SimulationEngine::on_failure(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.power.flat || result_.agvs[agv].finished_s) return;  // switched off: nothing to fail
  if (a.status.activity == AgvActivity::moving || a.status.activity == AgvActivity::servicing ||
      a.status.activity == AgvActivity::charging) {
    a.faults.failure_pending = true;  // stops once the move, the loading or the charge is over
    return;
  }
  if (a.status.activity == AgvActivity::waiting) end_wait(agv);
  break_down(agv);
}

void SimulationEngine::break_down(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  a.faults.failure_pending = false;
  drop_plans(agv);
  finish_pending(agv);
  end_stationary(agv);
  set_activity(agv, AgvActivity::broken);
  a.status.since_s = now_s();
  BreakdownRecord rec;
  rec.agv = agv;
  rec.time_s = now_s();
  rec.node = a.motion.node;
  result_.breakdowns.push_back(rec);
  a.faults.breakdown = result_.breakdowns.size() - 1;
  ++result_.agvs[agv].breakdowns;
  emit(TraceKind::breakdown, agv, a.motion.node);
  wake_all(safety_.take_node_waiters(a.motion.node));  // they may route around it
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
  const NodeIndex best = repairs_.nearest([&](NodeIndex n) { return route_m(agv, n); },
                                          [&](std::size_t k) { return !repairs_.holder_at(k); });
  if (best == kNoNode) {
    // Every repair bay is taken: wait at a park spot, not in an aisle.
    repairs_.enqueue(agv);
    const TaskPhase phase = a.work.phase;  // an order it carries stays its order
    go_rest(agv, IdleRule::nearest_park);
    if (a.work.task) a.work.phase = phase;
    if (a.work.goal == kNoNode || a.work.goal == a.motion.node) {
      // No free park spot (or it stands on one): it stays broken where it is
      // until a bay is free (on_repair_done sends it), neither idle nor parked.
      a.work.errand = Errand::none;
      a.work.goal = kNoNode;
      if (!a.work.task) a.work.phase = TaskPhase::idle;
      return;
    }
  } else {
    repairs_.claim(best, agv);
    a.work.errand = Errand::repair;
    a.work.goal = best;
    result_.breakdowns[*a.faults.breakdown].repair_node = best;
  }
  set_activity(agv, AgvActivity::halted);
  a.status.since_s = now_s();
  at_node(agv);
}

void SimulationEngine::on_repair_done(std::size_t agv) {
  note_progress();
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  result_.breakdowns[*a.faults.breakdown].repaired_s = now_s();
  a.faults.breakdown.reset();
  // Repaired in a bay it holds (not where it stood, on a layout without
  // bays): the bay goes to the first AGV waiting for one.
  if (repairs_.holder(a.motion.node) == agv) {
    repairs_.release(a.motion.node);
    if (const auto queued = repairs_.dequeue()) {
      const std::size_t next = *queued;
      repairs_.claim(a.motion.node, next);
      AgvRuntime& n = agvs_[next];
      claim_park(next, kNoNode);
      n.work.errand = Errand::repair;
      n.work.goal = a.motion.node;
      result_.breakdowns[*n.faults.breakdown].repair_node = a.motion.node;
      start_errand(next);
    }
  }
  emit(TraceKind::repaired, agv, a.motion.node);
  schedule(now_s() + failure_streams_[agv].next_gap_s(config_.breakdowns.mtbf_s), EventKind::failure, agv);
  set_activity(agv, AgvActivity::halted);
  a.status.since_s = now_s();
  resume_after_repair(agv);
}

void SimulationEngine::resume_after_repair(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.work.task) {
    const TaskRecord& rec = result_.tasks[*a.work.task];
    a.work.errand = Errand::order;
    a.work.goal = a.work.phase == TaskPhase::to_load ? rec.load_node : rec.unload_node;
  } else if (a.power.charger != kNoNode) {
    a.work.errand = Errand::charge;
    a.work.goal = a.power.charger;
  } else if (a.power.charge && !a.power.queued_for_charger) {
    send_to_charge(agv);  // asked for a charger before it broke down
    return;
  } else {
    go_rest(agv, config_.idle == IdleRule::stay ? IdleRule::nearest_park : config_.idle);
  }
  at_node(agv);
}

void SimulationEngine::drop_plans(std::size_t agv) {
  end_back_off(agv);
  agvs_[agv].motion.yield_to.clear();
}

}  // namespace agvsim
