// Decisions, moves, waits and deadlocks of the engine (see simulation_engine.hpp).
#include "simulation_engine.hpp"

#include "agvsim/graph/geometry.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace agvsim {
namespace {
// Headings closer than this count as the same direction of travel.
constexpr double kSameWay_rad = 0.7853981633974483;  // pi / 4
}  // namespace

void SimulationEngine::begin_pending(std::size_t agv, Action action) {
  AgvRuntime& a = agvs_[agv];
  Transition t;
  t.agv = agv;
  t.from = a.node;
  t.goal = a.goal;
  t.phase = a.phase;
  t.action = action;
  a.pending = t;
  a.pending_energy_start_j = result_.agvs[agv].energy_j;
  a.pending_start_s = now_s();
}

void SimulationEngine::finish_pending(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (!a.pending) return;
  Transition t = *a.pending;
  a.pending.reset();
  t.to = a.node;
  t.duration_s = now_s() - a.pending_start_s;
  t.energy_j = result_.agvs[agv].energy_j - a.pending_energy_start_j;
  t.reached_goal = a.node == t.goal;
  // Arriving home after the last task reports the step before the AGV turns idle.
  const bool home_for_good = a.phase == TaskPhase::returning && a.node == a.goal;
  const bool work_done = no_more_work(agv) && (a.phase == TaskPhase::idle || home_for_good);
  t.episode_done = stop_.has_value() || work_done;
  t.truncated = t.episode_done && !work_done;
  policy_->observe(t);
}

void SimulationEngine::on_decide(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  a.decide_scheduled = false;
  if (a.activity == AgvActivity::waiting) end_wait(agv);
  if (a.activity != AgvActivity::waiting && a.activity != AgvActivity::halted) return;
  at_node(agv);
}

void SimulationEngine::end_wait(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  a.waiting_for.reset();
  if (a.open_conflict) {
    result_.conflicts[*a.open_conflict].duration_s = now_s() - a.since_s;
    a.open_conflict.reset();
  }
  emit(TraceKind::wait_end, agv, a.node);
}

void SimulationEngine::decide(std::size_t agv, NodeIndex refused_to) {
  AgvRuntime& a = agvs_[agv];
  finish_pending(agv);
  DecisionContext ctx;
  ctx.agv = agv;
  ctx.node = a.node;
  ctx.heading_rad = a.heading_rad;
  ctx.phase = a.phase;
  ctx.goal = a.goal;
  ctx.payload_kg = a.payload_kg;
  ctx.refused_to = refused_to;
  ctx.world = this;
  const Decision d = policy_->decide(ctx);
  ++result_.agvs[agv].decisions;

  if (d.next == kNoNode && d.action == Action::halt) {
    begin_pending(agv, Action::halt);
    const double until = d.halt_until_s && *d.halt_until_s > now_s()
                             ? *d.halt_until_s
                             : now_s() + config_.motion.halt_duration_s;
    halt(agv, until);
    return;
  }
  const auto m = d.next != kNoNode ? maneuver_to(*layout_, a.node, a.heading_rad, d.next)
                                   : resolve_action(*layout_, a.node, a.heading_rad, d.action);
  const Action action = m ? (m->reverse ? Action::backward
                                        : action_for_relative_angle(m->turn_rad))
                          : d.action;
  begin_pending(agv, action);
  if (!m) {  // no edge that way: the AGV would hit an obstacle, so it stays
    ++result_.agvs[agv].invalid_moves;
    a.pending->invalid = true;
    halt(agv, now_s() + config_.motion.halt_duration_s);
    return;
  }
  if (const auto refusal = safety_.check(agv, a.node, m->arc)) {
    ++result_.agvs[agv].refused_moves;
    a.pending->refused = true;
    // A retry refused at the same place continues the first conflict.
    const bool same_place = refused_to == m->arc.to && a.last_conflict;
    if (!same_place) {
      ConflictRecord c;
      c.time_s = now_s();
      c.kind = classify(agv, m->arc, *refusal);
      c.agv = agv;
      c.blocker = refusal->blocker;
      c.node = m->arc.to;
      c.aisle = m->arc.aisle;
      result_.conflicts.push_back(c);
      for (auto* o : observers_) o->on_conflict(c);
      a.last_conflict = result_.conflicts.size() - 1;
    }
    if (refused_to == kNoNode) {  // one more chance to choose another way
      decide(agv, m->arc.to);
      return;
    }
    a.open_conflict = a.last_conflict;
    start_wait(agv, m->arc, *refusal);
    return;
  }
  a.last_conflict.reset();
  begin_maneuver(agv, *m);
}

ConflictKind SimulationEngine::classify(std::size_t agv, const Arc& arc,
                                        const Refusal& refusal) const {
  if (refusal.aisle != kNoAisle) return ConflictKind::head_on;
  const AgvRuntime& b = agvs_[refusal.blocker];
  const NodeIndex from = agvs_[agv].node;
  if (b.move) {
    // Leaving the node we want along our way, or driving to it along our aisle: we follow.
    if (b.move_from == arc.to || b.move->arc.aisle == arc.aisle) return ConflictKind::following;
    return ConflictKind::vertex;
  }
  // Standing there and wanting our node (or waiting for it): a swap.
  if (b.waiting_for == agv || b.goal == from) return ConflictKind::head_on;
  // Standing there facing our way: we caught up with it from behind.
  const double travel = heading_rad_of(*layout_, from, arc.to);
  if (std::abs(turn_angle_rad(b.heading_rad, travel)) < kSameWay_rad) return ConflictKind::following;
  return ConflictKind::vertex;
}

void SimulationEngine::halt(std::size_t agv, double until_s) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  set_activity(agv, AgvActivity::halted);
  emit(TraceKind::halt, agv, a.node, kNoNode, kNoAisle, until_s - now_s());
  a.decide_scheduled = true;
  schedule(until_s, EventKind::decide, agv);
}

void SimulationEngine::start_wait(std::size_t agv, const Arc& arc, const Refusal& refusal) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  set_activity(agv, AgvActivity::waiting);
  a.waiting_for = refusal.blocker;
  a.waiting_to = arc.to;
  if (refusal.aisle != kNoAisle) safety_.wait_for_aisle(agv, refusal.aisle);
  else safety_.wait_for_node(agv, refusal.node);
  emit(TraceKind::wait_begin, agv, a.node, arc.to, arc.aisle);
  nudge_if_idle(refusal.blocker);
  detect_deadlock(agv);
}

void SimulationEngine::wake(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.activity != AgvActivity::waiting || a.decide_scheduled) return;
  a.decide_scheduled = true;
  schedule(now_s(), EventKind::decide, agv);
}

void SimulationEngine::wake_all(const std::vector<std::size_t>& agvs) {
  for (std::size_t w : agvs) wake(w);
}

void SimulationEngine::begin_maneuver(std::size_t agv, const Maneuver& m) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  safety_.begin_move(agv, a.node, m.arc);
  a.move = m;
  a.move_from = a.node;
  set_activity(agv, AgvActivity::moving);
  if (a.pending) {
    a.pending->turn_rad = m.turn_rad;
    a.pending->speed_mps = (m.reverse ? -1.0 : 1.0) * cruise_speed_mps(config_.motion, m.arc, m.reverse);
  }
  if (std::abs(m.turn_rad) > 0.0) {
    emit(TraceKind::turn, agv, a.node, m.arc.to, m.arc.aisle, m.turn_rad);
    schedule(now_s() + turn_duration_s(config_.motion, m.turn_rad), EventKind::turn_done, agv);
  } else {
    depart(agv);
  }
}

void SimulationEngine::on_turn_done(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const Maneuver& m = *a.move;
  const double dt = turn_duration_s(config_.motion, m.turn_rad);
  result_.agvs[agv].moving_s += dt;
  add_travel_time(agv, dt);
  add_energy(agv, energy_.turn_j(m.turn_rad, config_.motion.max_turn_rate_radps, a.payload_kg));
  a.heading_rad = m.new_heading_rad;
  depart(agv);
}

void SimulationEngine::depart(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const Maneuver& m = *a.move;
  a.heading_rad = m.new_heading_rad;
  const double speed = cruise_speed_mps(config_.motion, m.arc, m.reverse);
  a.move_speed_mps = speed;
  const double duration = drive_duration_s(config_.motion, m.arc.length_m, speed);
  // The origin stays held until the AGV is a following gap away from it.
  const double gap_m = std::min(config_.motion.following_gap_m, m.arc.length_m);
  const double clear = drive_duration_s(config_.motion, gap_m, speed);
  emit(TraceKind::depart, agv, a.move_from, m.arc.to, m.arc.aisle);
  schedule(now_s() + std::min(clear, duration), EventKind::clear_origin, agv, a.move_from);
  schedule(now_s() + duration, EventKind::arrive, agv);
}

void SimulationEngine::on_clear_origin(std::size_t agv, NodeIndex node) {
  safety_.release_node(agv, node);
  wake_all(safety_.take_node_waiters(node));
}

void SimulationEngine::on_arrive(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const Maneuver m = *a.move;
  safety_.end_move(agv, a.move_from, m.arc);
  wake_all(safety_.take_aisle_waiters(m.arc.aisle));
  const double duration = drive_duration_s(config_.motion, m.arc.length_m, a.move_speed_mps);
  AgvRecord& r = result_.agvs[agv];
  r.moving_s += duration;
  add_travel_time(agv, duration);
  r.distance_m += m.arc.length_m;
  if (a.task) result_.tasks[*a.task].distance_m += m.arc.length_m;
  add_energy(agv, energy_.drive_j(m.arc.length_m, a.move_speed_mps, a.payload_kg,
                                  config_.motion.acceleration_mps2 > 0.0));
  if (a.pending) a.pending->distance_m += m.arc.length_m;
  a.node = m.arc.to;
  a.move.reset();
  set_activity(agv, AgvActivity::halted);
  a.since_s = now_s();
  emit(TraceKind::arrive, agv, a.node, kNoNode, m.arc.aisle);
  if (!a.refuge_path.empty() && a.refuge_path.front() == a.node) {
    a.refuge_path.pop_front();
    if (!a.flat && !a.failure_pending && continue_back_off(agv)) return;
  }
  at_node(agv);
}

void SimulationEngine::add_travel_time(std::size_t agv, double dt) {
  const AgvRuntime& a = agvs_[agv];
  if (!a.task) return;
  TaskRecord& order = result_.tasks[*a.task];
  if (a.errand == Errand::repair || a.breakdown) order.other_s += dt;
  else if (a.phase == TaskPhase::to_load) order.travel_empty_s += dt;
  else order.travel_loaded_s += dt;
}

void SimulationEngine::detect_deadlock(std::size_t agv) {
  // Follow the wait-for chain from the new waiter; each AGV waits for at most one.
  std::vector<std::size_t> chain{agv};
  std::size_t x = agv;
  while (true) {
    const auto& next = agvs_[x].waiting_for;
    if (!next) return;
    if (*next == agv) break;
    if (std::find(chain.begin(), chain.end(), *next) != chain.end()) return;
    chain.push_back(*next);
    x = *next;
  }
  DeadlockRecord rec;
  rec.time_s = now_s();
  rec.agvs = chain;
  rec.node = agvs_[agv].node;
  const auto backoff = resolver_->resolve(chain, *this);
  if (!backoff) {
    const auto retry = config_.unresolvable_deadlock_retry_s;
    rec.resolution = retry ? "none: the cycle decides again later" : "none";
    result_.deadlocks.push_back(rec);
    for (auto* o : observers_) o->on_deadlock(rec);
    if (!retry) {
      stop_ = RunStatus::unresolvable_deadlock;
      return;
    }
    for (std::size_t member : chain) {
      if (!agvs_[member].decide_scheduled) {
        agvs_[member].decide_scheduled = true;
        schedule(now_s() + *retry, EventKind::decide, member);
      }
    }
    return;
  }
  rec.mover = backoff->agv;
  rec.resolution = backoff->why;
  result_.deadlocks.push_back(rec);
  for (auto* o : observers_) o->on_deadlock(rec);
  AgvRuntime& mover = agvs_[backoff->agv];
  assert(!backoff->path.empty());
  // End the mover's wait without a decision: the resolver moves it.
  end_wait(backoff->agv);
  finish_pending(backoff->agv);
  mover.refuge_path.assign(backoff->path.begin(), backoff->path.end());
  mover.deadlock = result_.deadlocks.size() - 1;
  const bool moving = continue_back_off(backoff->agv);
  assert(moving && "the resolver offers only a move the safety layer grants");
  static_cast<void>(moving);
}

bool SimulationEngine::continue_back_off(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const auto close = [&] {
    if (a.deadlock) result_.deadlocks[*a.deadlock].resolved_s = now_s();
    a.deadlock.reset();
    a.refuge_path.clear();
  };
  if (a.refuge_path.empty()) {
    close();
    return false;
  }
  const auto m = maneuver_to(*layout_, a.node, a.heading_rad, a.refuge_path.front());
  if (!m || safety_.check(agv, a.node, m->arc)) {  // the way on closed: decide from here
    close();
    return false;
  }
  begin_maneuver(agv, *m);
  return true;
}

}  // namespace agvsim
