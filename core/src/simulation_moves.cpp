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
  t.from = a.motion.node;
  t.goal = a.work.goal;
  t.phase = a.work.phase;
  t.action = action;
  a.pending.transition = t;
  a.pending.energy_start_j = result_.agvs[agv].energy_j;
  a.pending.start_s = now_s();
}

void SimulationEngine::finish_pending(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (!a.pending.transition) return;
  Transition t = *a.pending.transition;
  a.pending.transition.reset();
  t.to = a.motion.node;
  t.duration_s = now_s() - a.pending.start_s;
  t.energy_j = result_.agvs[agv].energy_j - a.pending.energy_start_j;
  t.reached_goal = a.motion.node == t.goal;
  // Arriving home after the last task reports the step before the AGV turns idle.
  const bool home_for_good = a.work.phase == TaskPhase::returning && a.motion.node == a.work.goal;
  const bool work_done = no_more_work(agv) && (a.work.phase == TaskPhase::idle || home_for_good);
  t.episode_done = stop_.has_value() || work_done;
  t.truncated = t.episode_done && !work_done;
  policy_->observe(t);
}

void SimulationEngine::on_decide(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  a.wait.decide_scheduled = false;
  if (a.status.activity == AgvActivity::waiting) end_wait(agv);
  if (a.status.activity != AgvActivity::waiting && a.status.activity != AgvActivity::halted) return;
  if (a.motion.backing_off() && !a.power.flat && !a.faults.failure_pending && continue_back_off(agv)) return;
  at_node(agv);
}

void SimulationEngine::end_wait(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  // The conflict's duration is the wait's seconds as end_stationary books
  // them, so a spell split by a dispatch meanwhile still counts whole.
  end_stationary(agv);
  a.wait.waiting_for.reset();
  a.wait.open_conflict.reset();
  emit(TraceKind::wait_end, agv, a.motion.node);
}

std::size_t SimulationEngine::record_conflict(std::size_t agv, const Arc& arc, const Refusal& refusal) {
  ConflictRecord c;
  c.time_s = now_s();
  c.kind = classify(agv, arc, refusal);
  c.agv = agv;
  c.blocker = refusal.blocker;
  c.node = arc.to;
  c.aisle = arc.aisle;
  result_.conflicts.push_back(c);
  for (auto* o : observers_) o->on_conflict(c);
  return result_.conflicts.size() - 1;
}

void SimulationEngine::book_partial_move(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  assert(a.motion.move);
  const Maneuver& m = *a.motion.move;
  AgvRecord& r = result_.agvs[agv];
  if (!a.motion.departed_s) {  // still turning on the spot
    const double full_s = turn_duration_s(config_.motion, m.turn_rad);
    const double dt = now_s() - a.motion.move_since_s;
    if (dt <= 0.0 || full_s <= 0.0) return;
    r.moving_s += dt;
    add_travel_time(agv, dt);
    add_energy(agv, energy_.turn_j(m.turn_rad, config_.motion.max_turn_rate_radps, a.work.payload_kg) * dt / full_s);
    return;
  }
  // On the aisle: the share of the edge's time behind it, of its distance and
  // energy too (exact at constant speed; pro rata in time on a trapezoid).
  const double full_s = drive_duration_s(config_.motion, m.arc.length_m, a.motion.move_speed_mps);
  const double dt = now_s() - *a.motion.departed_s;
  if (dt <= 0.0 || full_s <= 0.0) return;
  const double share = std::min(1.0, dt / full_s);
  r.moving_s += dt;
  add_travel_time(agv, dt);
  r.distance_m += m.arc.length_m * share;
  if (a.work.task) result_.tasks[*a.work.task].distance_m += m.arc.length_m * share;
  add_energy(agv, share * energy_.drive_j(m.arc.length_m, a.motion.move_speed_mps, a.work.payload_kg,
                                          config_.motion.acceleration_mps2 > 0.0));
}

void SimulationEngine::decide(std::size_t agv, NodeIndex refused_to) {
  AgvRuntime& a = agvs_[agv];
  finish_pending(agv);
  DecisionContext ctx;
  ctx.agv = agv;
  ctx.node = a.motion.node;
  ctx.heading_rad = a.motion.heading_rad;
  ctx.phase = a.work.phase;
  ctx.goal = a.work.goal;
  ctx.payload_kg = a.work.payload_kg;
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
  const auto m = d.next != kNoNode ? maneuver_to(*layout_, a.motion.node, a.motion.heading_rad, d.next)
                                   : resolve_action(*layout_, a.motion.node, a.motion.heading_rad, d.action);
  const Action action = m ? (m->reverse ? Action::backward
                                        : action_for_relative_angle(m->turn_rad))
                          : d.action;
  begin_pending(agv, action);
  if (!m) {  // no edge that way: the AGV would hit an obstacle, so it stays
    ++result_.agvs[agv].invalid_moves;
    a.pending.transition->invalid = true;
    halt(agv, now_s() + config_.motion.halt_duration_s);
    return;
  }
  if (const auto refusal = entry_refusal(agv, a.motion.node, m->arc)) {
    ++result_.agvs[agv].refused_moves;
    a.pending.transition->refused = true;
    // A retry refused at the same place continues the first conflict.
    const bool same_place = refused_to == m->arc.to && a.wait.last_conflict;
    if (!same_place) a.wait.last_conflict = record_conflict(agv, m->arc, *refusal);
    if (refused_to == kNoNode) {  // one more chance to choose another way
      decide(agv, m->arc.to);
      return;
    }
    a.wait.open_conflict = a.wait.last_conflict;
    start_wait(agv, m->arc, *refusal);
    return;
  }
  a.wait.last_conflict.reset();
  begin_maneuver(agv, *m);
}

std::optional<Refusal> SimulationEngine::entry_refusal(std::size_t agv, NodeIndex from,
                                                      const Arc& arc) const {
  if (auto refusal = safety_.check(agv, from, arc)) return refusal;
  const CulDeSac* sac = cul_de_sacs_.containing(agvs_[agv].work.goal);
  if (!sac || sac->nodes.size() > config_.cul_de_sac_admission_max_nodes || sac->mouth != arc.to ||
      cul_de_sacs_.containing(from) == sac) {
    return std::nullopt;
  }
  for (NodeIndex n : sac->nodes) {
    const auto holder = safety_.holder(n);
    const auto claimer = safety_.claimer(n);
    if (holder && *holder != agv) return Refusal{*holder, n, kNoAisle};
    if (claimer && *claimer != agv) return Refusal{*claimer, n, kNoAisle};
  }
  return std::nullopt;
}

ConflictKind SimulationEngine::classify(std::size_t agv, const Arc& arc,
                                        const Refusal& refusal) const {
  if (refusal.aisle != kNoAisle) return ConflictKind::head_on;
  const AgvRuntime& b = agvs_[refusal.blocker];
  const NodeIndex from = agvs_[agv].motion.node;
  if (b.motion.move) {
    // Leaving the node we want along our way, or driving to it along our aisle: we follow.
    if (b.motion.move_from == arc.to || b.motion.move->arc.aisle == arc.aisle) return ConflictKind::following;
    return ConflictKind::vertex;
  }
  // Standing there and wanting our node (or waiting for it): a swap.
  if (b.wait.waiting_for == agv || b.work.goal == from) return ConflictKind::head_on;
  // Standing there facing our way: we caught up with it from behind.
  const double travel = heading_rad_of(*layout_, from, arc.to);
  if (std::abs(turn_angle_rad(b.motion.heading_rad, travel)) < kSameWay_rad) return ConflictKind::following;
  return ConflictKind::vertex;
}

void SimulationEngine::halt(std::size_t agv, double until_s) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  set_activity(agv, AgvActivity::halted);
  emit(TraceKind::halt, agv, a.motion.node, kNoNode, kNoAisle, until_s - now_s());
  a.wait.decide_scheduled = true;
  schedule(until_s, EventKind::decide, agv);
}

void SimulationEngine::start_wait(std::size_t agv, const Arc& arc, const Refusal& refusal) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  set_activity(agv, AgvActivity::waiting);
  a.wait.waiting_for = refusal.blocker;
  a.wait.waiting_to = arc.to;
  safety_.wait_for(agv, refusal);
  emit(TraceKind::wait_begin, agv, a.motion.node, arc.to, arc.aisle);
  nudge_if_idle(refusal.blocker);
  serve_bay_blockers();
  if (a.status.activity != AgvActivity::waiting) return;  // it handed its repair bay over
  detect_deadlock(agv);
}

void SimulationEngine::wake(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.status.activity != AgvActivity::waiting || a.wait.decide_scheduled) return;
  a.wait.decide_scheduled = true;
  schedule(now_s(), EventKind::decide, agv);
}

void SimulationEngine::wake_all(const std::vector<std::size_t>& agvs) {
  for (std::size_t w : agvs) wake(w);
}

void SimulationEngine::begin_maneuver(std::size_t agv, const Maneuver& m) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  safety_.begin_move(agv, a.motion.node, m.arc);
  a.motion.move = m;
  a.motion.move_from = a.motion.node;
  a.motion.move_since_s = now_s();
  a.motion.departed_s.reset();
  set_activity(agv, AgvActivity::moving);
  if (a.pending.transition) {
    a.pending.transition->turn_rad = m.turn_rad;
    a.pending.transition->speed_mps =
        (m.reverse ? -1.0 : 1.0) * cruise_speed_mps(config_.motion, m.arc, m.reverse);
  }
  if (std::abs(m.turn_rad) > 0.0) {
    emit(TraceKind::turn, agv, a.motion.node, m.arc.to, m.arc.aisle, m.turn_rad);
    schedule(now_s() + turn_duration_s(config_.motion, m.turn_rad), EventKind::turn_done, agv);
  } else {
    depart(agv);
  }
}

void SimulationEngine::on_turn_done(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const Maneuver& m = *a.motion.move;
  const double dt = turn_duration_s(config_.motion, m.turn_rad);
  result_.agvs[agv].moving_s += dt;
  add_travel_time(agv, dt);
  add_energy(agv, energy_.turn_j(m.turn_rad, config_.motion.max_turn_rate_radps, a.work.payload_kg));
  a.motion.heading_rad = m.new_heading_rad;
  depart(agv);
}

void SimulationEngine::depart(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const Maneuver& m = *a.motion.move;
  a.motion.heading_rad = m.new_heading_rad;
  const double speed = cruise_speed_mps(config_.motion, m.arc, m.reverse);
  a.motion.move_speed_mps = speed;
  a.motion.departed_s = now_s();
  const double duration = drive_duration_s(config_.motion, m.arc.length_m, speed);
  // The origin stays held until the AGV is a following gap away from it.
  const double gap_m = std::min(config_.motion.following_gap_m, m.arc.length_m);
  const double clear = drive_duration_s(config_.motion, gap_m, speed);
  emit(TraceKind::depart, agv, a.motion.move_from, m.arc.to, m.arc.aisle);
  schedule(now_s() + std::min(clear, duration), EventKind::clear_origin, agv, a.motion.move_from);
  schedule(now_s() + duration, EventKind::arrive, agv);
}

void SimulationEngine::on_clear_origin(std::size_t agv, NodeIndex node) {
  // In a rotation the node was handed over to the AGV behind at the start.
  if (safety_.holder(node) == agv) safety_.release_node(agv, node);
  wake_all(safety_.take_node_waiters(node));
  wake_all(safety_.take_zone_waiters());
}

void SimulationEngine::on_arrive(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const Maneuver m = *a.motion.move;
  safety_.end_move(agv, a.motion.move_from, m.arc);
  wake_all(safety_.take_aisle_waiters(m.arc.aisle));
  wake_all(safety_.take_zone_waiters());
  const double duration = drive_duration_s(config_.motion, m.arc.length_m, a.motion.move_speed_mps);
  AgvRecord& r = result_.agvs[agv];
  r.moving_s += duration;
  add_travel_time(agv, duration);
  r.distance_m += m.arc.length_m;
  if (a.work.task) result_.tasks[*a.work.task].distance_m += m.arc.length_m;
  add_energy(agv, energy_.drive_j(m.arc.length_m, a.motion.move_speed_mps, a.work.payload_kg,
                                  config_.motion.acceleration_mps2 > 0.0));
  if (a.pending.transition) a.pending.transition->distance_m += m.arc.length_m;
  a.motion.node = m.arc.to;
  a.motion.move.reset();
  ++a.motion.nodes_driven;
  set_activity(agv, AgvActivity::halted);
  a.status.since_s = now_s();
  emit(TraceKind::arrive, agv, a.motion.node, kNoNode, m.arc.aisle);
  if (!a.motion.refuge_path.empty() && a.motion.refuge_path.front() == a.motion.node) {
    a.motion.refuge_path.pop_front();
    if (!a.power.flat && !a.faults.failure_pending && continue_back_off(agv)) return;
  }
  at_node(agv);
}

void SimulationEngine::add_travel_time(std::size_t agv, double dt) {
  const AgvRuntime& a = agvs_[agv];
  if (!a.work.task) return;
  TaskRecord& order = result_.tasks[*a.work.task];
  if (a.work.errand == Errand::repair || a.faults.breakdown) order.other_s += dt;
  else if (a.work.phase == TaskPhase::to_load) order.travel_empty_s += dt;
  else order.travel_loaded_s += dt;
}

}  // namespace agvsim
