// Deadlocks and the progress watchdog (see simulation_engine.hpp): finding a
// wait-for cycle, carrying out the resolver's answer (a rotation, or
// back-offs to refuges claimed in the safety layer), and noticing a fleet
// that has stopped getting anywhere.
#include "simulation_engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <optional>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

// The world as the engine sees it, except that the moves of a rotation the
// traffic zones refuse are closed lanes: the resolver, asked again, finds no
// rotation and plans a back-off to a refuge instead. Without this the cycle
// would retry the same rotation until the watchdog ends the run.
class RotationBarredView final : public WorldView {
 public:
  RotationBarredView(const WorldView& world, const Resolution& rotation) : world_(world) {
    for (const ClearingMove& m : rotation.moves) barred_.emplace_back(m.agv, m.path.front());
  }
  const Layout& layout() const override { return world_.layout(); }
  const MotionConfig& motion() const override { return world_.motion(); }
  const EnergyModel& energy() const override { return world_.energy(); }
  double now_s() const override { return world_.now_s(); }
  std::size_t agv_count() const override { return world_.agv_count(); }
  AgvSnapshot agv(std::size_t index) const override { return world_.agv(index); }
  std::optional<std::size_t> node_holder(NodeIndex node) const override { return world_.node_holder(node); }
  bool can_move(std::size_t agv, NodeIndex to) const override { return world_.can_move(agv, to); }
  bool lane_open(std::size_t agv, NodeIndex to) const override {
    if (std::find(barred_.begin(), barred_.end(), std::pair{agv, to}) != barred_.end()) return false;
    return world_.lane_open(agv, to);
  }
  double state_of_charge(std::size_t agv) const override { return world_.state_of_charge(agv); }

 private:
  const WorldView& world_;
  std::vector<std::pair<std::size_t, NodeIndex>> barred_;
};

}  // namespace

void SimulationEngine::detect_deadlock(std::size_t agv) {
  // Follow the wait-for chain from the new waiter; each AGV waits for at most one.
  std::vector<std::size_t> chain{agv};
  std::size_t x = agv;
  while (true) {
    const auto& next = agvs_[x].wait.waiting_for;
    if (!next) return;
    if (*next == agv) break;
    if (std::find(chain.begin(), chain.end(), *next) != chain.end()) return;
    chain.push_back(*next);
    x = *next;
  }
  // Only AGVs standing still form a deadlock; one already driving will move on.
  for (std::size_t member : chain) {
    if (agvs_[member].status.activity != AgvActivity::waiting) return;
  }
  DeadlockRecord rec;
  rec.time_s = now_s();
  rec.agvs = chain;
  rec.node = agvs_[agv].motion.node;
  ResolverAnswer answer = resolver_->resolve(chain, *this);
  if (answer.resolution && answer.resolution->kind == ResolutionKind::rotate && !zones_admit(*answer.resolution)) {
    // Two of the cycle would be inside one zone at once: resolved another
    // way (a back-off), the zones' rules kept.
    const RotationBarredView barred(*this, *answer.resolution);
    answer = resolver_->resolve(chain, barred);
    constexpr const char* kRefused = "the rotation would break a traffic zone's rule";
    if (answer.resolution && answer.resolution->kind == ResolutionKind::rotate) {
      // A resolver that rotates whatever the lanes say: wait and try again.
      answer = ResolverAnswer{std::nullopt, false, kRefused};
    } else if (answer.resolution) {
      answer.resolution->why = fmt::format("{}: {}", kRefused, answer.resolution->why);
    } else {
      answer.why = fmt::format("{}; {}", kRefused, answer.why.empty() ? "none" : answer.why);
    }
  }
  if (!answer.resolution) {
    rec.resolution = answer.why.empty() ? "none" : answer.why;
    result_.deadlocks.push_back(rec);
    for (auto* o : observers_) o->on_deadlock(rec);
    const auto retry = config_.unresolvable_deadlock_retry_s;
    if (answer.unresolvable && !retry) {
      stop_ = RunStatus::unresolvable_deadlock;
      return;
    }
    // Temporary (or retried on request): the cycle's AGVs decide again later,
    // and each new wait asks the resolver again.
    const double after_s = answer.unresolvable ? *retry : config_.deadlock_recheck_s;
    for (std::size_t member : chain) {
      if (!agvs_[member].wait.decide_scheduled) {
        agvs_[member].wait.decide_scheduled = true;
        schedule(now_s() + after_s, EventKind::decide, member);
      }
    }
    return;
  }
  const Resolution& r = *answer.resolution;
  rec.mover = r.mover();
  rec.resolution = r.why;
  result_.deadlocks.push_back(rec);
  for (auto* o : observers_) o->on_deadlock(rec);
  const std::size_t record = result_.deadlocks.size() - 1;
  if (r.kind == ResolutionKind::rotate) {
    rotate(r);
    result_.deadlocks[record].resolved_s = now_s();
    return;
  }
  std::vector<std::size_t> yield_to;
  for (std::size_t member : chain) {
    if (member != r.mover()) yield_to.push_back(member);
  }
  for (const ClearingMove& m : r.moves) {
    start_back_off(m.agv, m.path, m.agv == r.mover() ? std::optional(record) : std::nullopt, yield_to);
  }
}

bool SimulationEngine::zones_admit(const Resolution& r) const {
  if (!safety_.has_zones()) return true;
  // The rotation on a copy of the safety layer, step by step as rotate does it.
  SafetyLayer trial = safety_;
  for (const ClearingMove& m : r.moves) trial.release_node(m.agv, agvs_[m.agv].motion.node);
  for (const ClearingMove& m : r.moves) {
    const AgvRuntime& a = agvs_[m.agv];
    const auto man = maneuver_to(*layout_, a.motion.node, a.motion.heading_rad, m.path.front());
    if (!man || trial.check(m.agv, a.motion.node, man->arc)) return false;
    trial.begin_move(m.agv, a.motion.node, man->arc);
  }
  return true;
}

void SimulationEngine::rotate(const Resolution& r) {
  // Everybody leaves its node at once: hand each node over to the AGV behind
  // before any move is granted (rotation_of checked the timing).
  for (const ClearingMove& m : r.moves) {
    end_wait(m.agv);
    finish_pending(m.agv);
    safety_.release_node(m.agv, agvs_[m.agv].motion.node);
  }
  wake_all(safety_.take_zone_waiters());
  for (const ClearingMove& m : r.moves) {
    AgvRuntime& a = agvs_[m.agv];
    const auto man = maneuver_to(*layout_, a.motion.node, a.motion.heading_rad, m.path.front());
    assert(man && !safety_.check(m.agv, a.motion.node, man->arc));
    // Like a back-off, a move the resolver makes is no decision of the policy's.
    begin_maneuver(m.agv, *man);
  }
}

void SimulationEngine::start_back_off(std::size_t agv, const std::vector<NodeIndex>& path,
                                      std::optional<std::size_t> record,
                                      const std::vector<std::size_t>& yield_to) {
  AgvRuntime& a = agvs_[agv];
  assert(!path.empty());
  end_back_off(agv);  // a back-off still under way gives way to the new one
  if (a.status.activity == AgvActivity::waiting) end_wait(agv);
  finish_pending(agv);
  a.motion.refuge_path.assign(path.begin(), path.end());
  a.motion.deadlock = record;
  a.motion.back_off_since_s = now_s();
  for (NodeIndex n : path) safety_.claim(agv, n);
  // At the refuge it stays until those it made way for have driven past.
  a.motion.yield_to.clear();
  for (std::size_t y : yield_to) a.motion.yield_to.emplace_back(y, agvs_[y].motion.nodes_driven);
  a.motion.yield_nodes = path.size() + 1;
  if (a.status.activity == AgvActivity::idle) {
    end_stationary(agv);
    set_activity(agv, AgvActivity::halted);
  }
  if (a.status.activity == AgvActivity::halted || a.status.activity == AgvActivity::waiting) {
    // No back-off after all: a waiting AGV (its wait closed above) decides anew.
    if (!continue_back_off(agv)) wake(agv);
  }
  // Moving (it was only just granted a move): it goes on at its next node.
}

bool SimulationEngine::continue_back_off(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.motion.refuge_path.empty()) {
    end_back_off(agv);
    a.motion.yield_until_s = now_s() + config_.yield_max_s;
    return false;
  }
  const auto m = maneuver_to(*layout_, a.motion.node, a.motion.heading_rad, a.motion.refuge_path.front());
  if (!m) {
    end_back_off(agv);
    return false;
  }
  if (const auto refusal = safety_.check(agv, a.motion.node, m->arc)) {
    // The AGV ahead is still clearing the way: wait for it, within patience.
    if (now_s() >= a.motion.back_off_since_s + config_.back_off_patience_s) {
      end_back_off(agv);
      return false;
    }
    // A refused move like any other: its wait is a conflict of its own.
    ++result_.agvs[agv].refused_moves;
    a.wait.last_conflict = record_conflict(agv, m->arc, *refusal);
    end_stationary(agv);
    a.wait.open_conflict = a.wait.last_conflict;
    set_activity(agv, AgvActivity::waiting);
    a.wait.waiting_for = refusal->blocker;
    a.wait.waiting_to = m->arc.to;
    safety_.wait_for(agv, *refusal);
    emit(TraceKind::wait_begin, agv, a.motion.node, m->arc.to, m->arc.aisle);
    if (!a.wait.decide_scheduled) {  // patience runs out even if nobody wakes it
      a.wait.decide_scheduled = true;
      schedule(a.motion.back_off_since_s + config_.back_off_patience_s, EventKind::decide, agv);
    }
    return true;
  }
  begin_maneuver(agv, *m);
  return true;
}

void SimulationEngine::end_back_off(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.motion.deadlock) result_.deadlocks[*a.motion.deadlock].resolved_s = now_s();
  a.motion.deadlock.reset();
  for (NodeIndex n : a.motion.refuge_path) {
    if (safety_.release_claim(agv, n)) wake_all(safety_.take_node_waiters(n));
  }
  a.motion.refuge_path.clear();
}

bool SimulationEngine::yielding(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  if (a.motion.yield_to.empty()) return false;
  const bool passed = std::all_of(a.motion.yield_to.begin(), a.motion.yield_to.end(), [&](const auto& y) {
    const AgvRuntime& other = agvs_[y.first];
    return other.motion.nodes_driven >= y.second + a.motion.yield_nodes || other.work.goal == kNoNode ||
           other.power.flat || other.faults.out_of_service();
  });
  if (passed || now_s() >= a.motion.yield_until_s) {
    a.motion.yield_to.clear();
    return false;
  }
  return true;
}

void SimulationEngine::note_progress() {
  last_progress_s_ = now_s();
  if (!result_.gridlocks.empty() && !result_.gridlocks.back().freed_s) {
    result_.gridlocks.back().freed_s = now_s();
  }
}

bool SimulationEngine::work_pending() const {
  if (!waiting_.empty()) return true;
  return std::any_of(agvs_.begin(), agvs_.end(), [](const AgvRuntime& a) { return a.work.task.has_value(); });
}

void SimulationEngine::check_progress() {
  if (config_.watchdog_s <= 0.0 || stop_) return;
  // Charging and repairs are progress of their own kind, and with no work
  // pending there is nothing to make progress on.
  const bool busy = std::any_of(agvs_.begin(), agvs_.end(), [](const AgvRuntime& a) {
    return a.status.activity == AgvActivity::charging || a.status.activity == AgvActivity::broken;
  });
  if (busy || !work_pending()) {
    last_progress_s_ = now_s();
    return;
  }
  if (now_s() - last_progress_s_ < config_.watchdog_s) return;
  const bool open = !result_.gridlocks.empty() && !result_.gridlocks.back().freed_s;
  if (open || !config_.shift_s) {
    if (!open) record_gridlock();
    stop_ = RunStatus::gridlock;
    return;
  }
  record_gridlock();
  // A shift goes on if the resolver frees the fleet: every waiting AGV's
  // chain goes to the resolver again, every stuck AGV decides again.
  last_progress_s_ = now_s();
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    if (agvs_[i].status.activity == AgvActivity::waiting) detect_deadlock(i);
  }
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    AgvRuntime& a = agvs_[i];
    const bool stuck = a.status.activity == AgvActivity::waiting || a.status.activity == AgvActivity::halted;
    if (stuck && !a.wait.decide_scheduled) {
      a.wait.decide_scheduled = true;
      schedule(now_s(), EventKind::decide, i);
    }
  }
}

void SimulationEngine::record_gridlock() {
  GridlockRecord g;
  g.time_s = now_s();
  g.since_s = last_progress_s_;
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    const AgvRuntime& a = agvs_[i];
    if (a.work.goal == kNoNode && !a.work.task) continue;
    const AgvActivity act = a.status.activity;
    if (act != AgvActivity::waiting && act != AgvActivity::halted && act != AgvActivity::moving) continue;
    g.agvs.push_back(i);
    g.nodes.push_back(a.motion.node);
    if (a.work.task) ++g.orders_affected;
  }
  g.orders_affected += waiting_.size();
  result_.gridlocks.push_back(g);
  for (std::size_t i : g.agvs) emit(TraceKind::gridlock, i, agvs_[i].motion.node);
}

bool SimulationEngine::end_out_of_events() {
  if (all_done()) return true;
  // Nothing will ever happen again, yet work is undone: what is left is
  // held by flat batteries (an AGV with orders that ran empty, or one
  // standing in the others' way for good). A gridlock, found at once
  // instead of after watchdog_s of samples. A shift runs its clock out
  // (the watchdog records the gridlock), as it does after any gridlock.
  if (config_.shift_s) return false;
  if (result_.gridlocks.empty() || result_.gridlocks.back().freed_s) record_gridlock();
  stop_ = RunStatus::gridlock;
  return true;
}

}  // namespace agvsim
