// Orders: release (with the rack-stock check), assignment, the way to each
// endpoint and the loading and unloading there (see simulation_engine.hpp).
#include "simulation_engine.hpp"

#include <algorithm>
#include <cassert>
#include <string>

namespace agvsim {

void SimulationEngine::on_release(std::size_t task) {
  const Task& order = tasks_[task];
  emit(TraceKind::task_release, fixed_agv_[task], kNoNode, kNoNode, kNoAisle, static_cast<double>(task));
  std::string why;
  const auto pickup = stock_.choose_pickup(order.load_nodes, *layout_, why);
  const auto dropoff = pickup ? stock_.choose_dropoff(order.unload_nodes, *layout_, why) : std::nullopt;
  if (!pickup || !dropoff) {
    order_state_[task] = OrderState::refused;
    result_.tasks[task].refused = why;
    ++result_.orders_refused;
    ++orders_finished_;
    --outstanding_;
    --tasks_left_[fixed_agv_[task]];
    emit(TraceKind::order_refused, fixed_agv_[task], kNoNode, kNoNode, kNoAisle, static_cast<double>(task));
    return;
  }
  // A stocked slot is fixed now: the units were promised from that one.
  if (stock_.tracks(*pickup)) tasks_[task].load_nodes = {*pickup};
  if (stock_.tracks(*dropoff)) tasks_[task].unload_nodes = {*dropoff};
  stock_.promise_pick(*pickup);
  stock_.promise_drop(*dropoff);
  order_state_[task] = OrderState::waiting;
  // Highest priority first, then release order (events come in time order).
  const auto pos = std::find_if(waiting_.begin(), waiting_.end(), [&](std::size_t w) {
    return tasks_[w].priority < order.priority;
  });
  waiting_.insert(pos, task);
  request_dispatch();
}

void SimulationEngine::assign_order(std::size_t agv, std::size_t t) {
  AgvRuntime& a = agvs_[agv];
  assert(order_state_[t] == OrderState::waiting && !a.work.task);
  // Close the spell before the order: the time until now was not the order's.
  if (a.status.activity != AgvActivity::moving) end_stationary(agv);
  order_state_[t] = OrderState::assigned;
  waiting_.erase(std::find(waiting_.begin(), waiting_.end(), t));
  --outstanding_;
  claim_park(agv, kNoNode);
  a.work.task = t;
  a.work.phase = TaskPhase::to_load;
  a.work.errand = Errand::order;
  a.work.goal = choose_endpoint(agv, tasks_[t].load_nodes);
  TaskRecord& rec = result_.tasks[t];
  rec.agv = agv;
  rec.start_s = now_s();
  rec.load_node = a.work.goal;
  rec.dispatch_wait_s = now_s() - rec.release_s;
  emit(TraceKind::dispatch, agv, a.motion.node, a.work.goal, kNoAisle, static_cast<double>(t));
  start_errand(agv);
}

NodeIndex SimulationEngine::choose_endpoint(std::size_t agv,
                                            const std::vector<NodeIndex>& candidates) const {
  if (candidates.size() > 1 && agvs_[agv].work.task) {
    // The policy may choose (eco: by energy); the phase is already the new one.
    const AgvRuntime& a = agvs_[agv];
    const Task& task = tasks_[*a.work.task];
    const bool loading = a.work.phase == TaskPhase::to_load;
    const double payload_kg = task.payload_kg.value_or(config_.energy.default_payload_kg);
    const EndpointChoice choice{agv, a.work.phase, candidates,
                                loading ? std::span<const NodeIndex>(task.unload_nodes)
                                        : std::span<const NodeIndex>(&homes_[agv], 1),
                                loading ? 0.0 : payload_kg, loading ? payload_kg : 0.0, this};
    if (const auto chosen = policy_->choose_endpoint(choice)) {
      assert(std::find(candidates.begin(), candidates.end(), *chosen) != candidates.end());
      if (std::find(candidates.begin(), candidates.end(), *chosen) != candidates.end()) return *chosen;
    }
  }
  // Fewest AGVs already heading there, then the nearest in a straight line.
  const Point here = layout_->node(agvs_[agv].motion.node).position;
  NodeIndex best = candidates.front();
  std::size_t best_claims = 0;
  double best_d = 0.0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const NodeIndex c = candidates[k];
    const auto claims = static_cast<std::size_t>(std::count_if(
        agvs_.begin(), agvs_.end(), [c](const AgvRuntime& o) { return o.work.goal == c; }));
    const double d = distance_m(here, layout_->node(c).position);
    if (k == 0 || claims < best_claims || (claims == best_claims && d < best_d)) {
      best = c;
      best_claims = claims;
      best_d = d;
    }
  }
  return best;
}

void SimulationEngine::at_node(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  // Run empty on the last edge to its charger: it plugs in (the charger
  // supplies its draw) instead of standing flat on the charger for good.
  const bool at_charger = a.work.errand == Errand::charge && a.motion.node == a.work.goal;
  if (a.power.flat && !at_charger) {
    go_flat(agv);
    return;
  }
  if (a.faults.failure_pending) {
    break_down(agv);
    return;
  }
  if (a.work.goal == kNoNode) {
    become_idle(agv);
    return;
  }
  if (a.motion.node != a.work.goal) {
    // On its way to rest it can take an order: let the dispatcher act first.
    if (a.work.errand == Errand::park && !waiting_.empty() && a.work.paused_for_dispatch_s != now_s() &&
        available(agv)) {
      a.work.paused_for_dispatch_s = now_s();
      request_dispatch();
      a.wait.decide_scheduled = true;
      schedule(now_s(), EventKind::decide, agv);
      return;
    }
    if (yielding(agv)) {  // at a refuge, making way for the AGVs of a deadlock
      halt(agv, now_s() + config_.motion.halt_duration_s);
      return;
    }
    decide(agv, kNoNode);
    return;
  }
  finish_pending(agv);
  end_stationary(agv);
  arrived_at_goal(agv);
  a.status.since_s = now_s();
}

void SimulationEngine::arrived_at_goal(std::size_t agv) {
  note_progress();
  AgvRuntime& a = agvs_[agv];
  const MotionConfig& m = config_.motion;
  switch (a.work.errand) {
    case Errand::order:
      set_activity(agv, AgvActivity::servicing);
      if (a.work.phase == TaskPhase::to_load) {
        emit(TraceKind::load_begin, agv, a.motion.node);
        schedule(now_s() + m.load_duration_s, EventKind::service_done, agv);
      } else {
        emit(TraceKind::unload_begin, agv, a.motion.node);
        schedule(now_s() + m.unload_duration_s, EventKind::service_done, agv);
      }
      break;
    case Errand::charge: begin_charging(agv); break;
    case Errand::repair:
      set_activity(agv, AgvActivity::broken);
      schedule(now_s() + config_.breakdowns.repair_s, EventKind::repair_done, agv);
      break;
    case Errand::park:
      if (a.faults.breakdown) {  // waits here, still broken, for a free repair bay
        a.work.errand = Errand::none;
        a.work.goal = kNoNode;
        set_activity(agv, AgvActivity::broken);
        break;
      }
      become_idle(agv);
      break;
    case Errand::none: become_idle(agv); break;
  }
}

void SimulationEngine::on_service_done(std::size_t agv) {
  note_progress();
  AgvRuntime& a = agvs_[agv];
  // A bay's work in progress drops: orders held back for it may go now.
  if (!waiting_.empty() && config_.max_agvs_per_bay > 0 && is_bay(a.motion.node)) request_dispatch();
  end_stationary(agv);
  const std::size_t t = *a.work.task;
  TaskRecord& rec = result_.tasks[t];
  const NodeIndex here = a.motion.node;
  if (a.work.phase == TaskPhase::to_load) {
    emit(TraceKind::load_end, agv, here);
    stock_.pick(here);
    if (stock_.tracks(here)) result_.rack_fill.push_back({now_s(), here, stock_.fill(here)});
    rec.pickup_s = now_s();
    a.work.phase = TaskPhase::loaded;
    a.work.payload_kg = tasks_[t].payload_kg.value_or(config_.energy.default_payload_kg);
    a.work.goal = choose_endpoint(agv, tasks_[t].unload_nodes);
    rec.unload_node = a.work.goal;
    set_activity(agv, AgvActivity::halted);
    a.status.since_s = now_s();
    at_node(agv);
    return;
  }
  emit(TraceKind::unload_end, agv, here);
  stock_.drop(here);
  if (stock_.tracks(here)) result_.rack_fill.push_back({now_s(), here, stock_.fill(here)});
  rec.complete_s = now_s();
  order_state_[t] = OrderState::done;
  ++result_.tasks_completed;
  ++orders_finished_;
  result_.makespan_s = std::max(result_.makespan_s, now_s());
  ++result_.agvs[agv].tasks_done;
  --tasks_left_[fixed_agv_[t]];
  a.work.payload_kg = 0.0;
  a.work.task.reset();
  set_activity(agv, AgvActivity::halted);
  a.status.since_s = now_s();
  after_order(agv);
}

}  // namespace agvsim
