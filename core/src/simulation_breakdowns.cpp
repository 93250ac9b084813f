// Breakdowns: failure, the technician, the drive to a repair bay (or a park
// spot to wait for one), repair, and resuming the order (docs/shifts.md).
#include "simulation_engine.hpp"

#include <algorithm>
#include <cassert>
#include <optional>

namespace agvsim {

void SimulationEngine::on_failure(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.power.flat || result_.agvs[agv].finished_s) return;  // switched off: nothing to fail
  // Kept on at rest (charge_parked_after_last_task) with its last task done
  // in a run of fixed tasks: it works no more, so it wears no more, and its
  // next failure is not drawn. Else such AGVs broke down and were repaired,
  // one after the other, until the time limit (issue 18). A shift's idle
  // AGVs wait for orders to come, and keep failing.
  const bool no_work_to_come =
      dispatcher_->uses_fixed_agv() ? tasks_left_[agv] == 0 : orders_finished_ == tasks_.size();
  if (!config_.shift_s && no_work_to_come && a.status.activity == AgvActivity::idle && a.work.goal == kNoNode &&
      !a.power.queued_for_charger && !a.power.charge) {
    return;
  }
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
                                          [&](std::size_t k) {
                                            return !repairs_.holder_at(k) && !flat_at(repairs_.spots()[k]);
                                          });
  if (best == kNoNode) {
    // Every repair bay is taken: wait at a park spot, not in an aisle.
    repairs_.enqueue(agv);
    a.faults.queued_for_bay = true;
    // One on its way to a bay may have begun waiting for it before it was
    // queued (while the technician was at work): it is served first now.
    serve_bay_blockers();
    if (a.work.errand == Errand::repair) return;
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
    offer_free_repair_bay(a.motion.node);
  }
  emit(TraceKind::repaired, agv, a.motion.node);
  schedule(now_s() + failure_streams_[agv].next_gap_s(config_.breakdowns.mtbf_s), EventKind::failure, agv);
  set_activity(agv, AgvActivity::halted);
  a.status.since_s = now_s();
  resume_after_repair(agv);
}

void SimulationEngine::offer_free_repair_bay(NodeIndex bay) {
  // A flat AGV never drives there; one served out of turn (hand_bay_to_blocker) is no longer queued.
  const auto skip = [&](std::size_t k) { return agvs_[k].power.flat || !agvs_[k].faults.queued_for_bay; };
  std::optional<std::size_t> queued = repairs_.dequeue();
  while (queued && skip(*queued)) queued = repairs_.dequeue();
  if (!queued) return;
  const std::size_t next = *queued;
  repairs_.claim(bay, next);
  AgvRuntime& n = agvs_[next];
  n.faults.queued_for_bay = false;
  claim_park(next, kNoNode);
  n.work.errand = Errand::repair;
  n.work.goal = bay;
  result_.breakdowns[*n.faults.breakdown].repair_node = bay;
  start_errand(next);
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

void SimulationEngine::serve_bay_blockers() {
  if (repairs_.empty()) return;
  // The first in the queue got a bay, but a later one, broken where it
  // stood for want of a free park spot, stands in its way (directly, or at
  // the end of a chain of AGVs waiting for each other): none would ever
  // move. The one in the way is served first; the other waits broken where
  // it is, queued again.
  for (std::size_t h = 0; h < agvs_.size(); ++h) {
    const AgvRuntime& a = agvs_[h];
    if (a.status.activity != AgvActivity::waiting || a.work.errand != Errand::repair) continue;
    if (repairs_.holder(a.work.goal) != h) continue;
    std::size_t end = h;
    for (std::size_t steps = 0; steps <= agvs_.size(); ++steps) {  // a cycle is the resolver's
      const AgvRuntime& e = agvs_[end];
      if (e.status.activity != AgvActivity::waiting || !e.wait.waiting_for) break;
      end = *e.wait.waiting_for;
    }
    const AgvRuntime& b = agvs_[end];
    if (end != h && b.status.activity == AgvActivity::broken && b.faults.queued_for_bay && !b.power.flat) {
      hand_bay_to(h, end);
    }
  }
}

void SimulationEngine::hand_bay_to(std::size_t agv, std::size_t blocker) {
  AgvRuntime& a = agvs_[agv];
  AgvRuntime& b = agvs_[blocker];
  const NodeIndex bay = a.work.goal;
  end_wait(agv);
  set_activity(agv, AgvActivity::broken);
  a.status.since_s = now_s();
  a.work.errand = Errand::none;
  a.work.goal = kNoNode;
  repairs_.release(bay);
  repairs_.enqueue(agv);
  a.faults.queued_for_bay = true;
  // Its place in the queue is now the blocker's: that one is dropped from
  // the queue when it comes up (offer_free_repair_bay skips it).
  b.faults.queued_for_bay = false;
  repairs_.claim(bay, blocker);
  claim_park(blocker, kNoNode);
  b.work.errand = Errand::repair;
  b.work.goal = bay;
  result_.breakdowns[*b.faults.breakdown].repair_node = bay;
  start_errand(blocker);
}

void SimulationEngine::drop_plans(std::size_t agv) {
  end_back_off(agv);
  agvs_[agv].motion.yield_to.clear();
}

}  // namespace agvsim
