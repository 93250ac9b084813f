#include "simulation_engine.hpp"

#include "agvsim/core/lower_bound.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace agvsim {
namespace {
// Among events at the same instant, releases of resources run before the
// decisions that may want them, so a freed node is seen as free.
int priority_of(EventKind kind) { return static_cast<int>(kind); }
}  // namespace

SimulationEngine::SimulationEngine(const Layout& layout, std::vector<Task> tasks,
                                   SimulationConfig config, RoutingPolicy& policy,
                                   std::unique_ptr<DeadlockResolver> resolver,
                                   std::unique_ptr<Dispatcher> dispatcher)
    : layout_(&layout),
      tasks_(std::move(tasks)),
      config_(config),
      policy_(&policy),
      resolver_(resolver ? std::move(resolver) : make_default_resolver()),
      dispatcher_(std::move(dispatcher)),
      energy_(config.energy),
      safety_(layout) {
  const std::size_t fleet = config_.agv_count ? config_.agv_count : fleet_size_for(tasks_);
  homes_ = default_home_nodes(layout, fleet);
  agvs_.resize(fleet);
  tasks_left_.assign(fleet, 0);
  result_.agvs.resize(fleet);
  result_.tasks.resize(tasks_.size());
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    const Task& task = tasks_[t];
    if (task.load_nodes.empty() || task.unload_nodes.empty()) {
      throw std::invalid_argument("task '" + task.id + "' has no load or unload node");
    }
    const std::size_t agv = task.agv.value_or(t % fleet);
    if (agv >= fleet) {
      throw std::invalid_argument("task '" + task.id + "' is fixed to AGV " +
                                  std::to_string(agv + 1) + " but the fleet has " +
                                  std::to_string(fleet));
    }
    task_agv_.push_back(agv);
    ++tasks_left_[agv];
    result_.tasks[t].task = t;
    result_.tasks[t].release_s = task.release_s;
  }
  // Also refuses, before anything runs, a task no AGV route can serve.
  result_.energy_lower_bound_j = energy_lower_bound_j(*layout_, tasks_, homes_, config_.motion, energy_);
}

AgvSnapshot SimulationEngine::agv(std::size_t index) const {
  const AgvRuntime& a = agvs_.at(index);
  return AgvSnapshot{a.node, a.move ? a.move->arc.to : kNoNode, a.heading_rad, a.activity,
                     a.phase, a.goal};
}

std::optional<std::size_t> SimulationEngine::node_holder(NodeIndex node) const {
  return safety_.holder(node);
}

bool SimulationEngine::can_move(std::size_t agv, NodeIndex to) const {
  const auto arc = layout_->arc_between(agvs_.at(agv).node, to);
  return arc && !safety_.check(agv, agvs_[agv].node, *arc);
}

void SimulationEngine::schedule(double time_s, EventKind kind, std::size_t agv,
                                std::uint32_t value) {
  queue_.schedule(time_s, priority_of(kind), SimEvent{kind, static_cast<std::uint32_t>(agv), value});
}

void SimulationEngine::emit(TraceKind kind, std::size_t agv, NodeIndex node, NodeIndex to,
                            AisleIndex aisle, double value) {
  if (observers_.empty()) return;
  const TraceEvent e{now_s(), kind, agv, node, to, aisle, value};
  for (auto* o : observers_) o->on_trace(e);
}

void SimulationEngine::add_energy(std::size_t agv, double energy_j) {
  AgvRuntime& a = agvs_[agv];
  AgvRecord& r = result_.agvs[agv];
  r.energy_j += energy_j;
  r.energy_by_phase_j[static_cast<std::size_t>(a.phase)] += energy_j;
  if (a.task) result_.tasks[*a.task].energy_j += energy_j;
}

RunResult SimulationEngine::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    AgvRuntime& a = agvs_[i];
    a.node = homes_[i];
    result_.agvs[i].home_node = homes_[i];
    const auto arcs = layout_->arcs_from(a.node);
    // Park spots are spurs: start facing the way out, so leaving needs no turn.
    if (!arcs.empty()) a.heading_rad = heading_rad_of(*layout_, a.node, arcs.front().to);
    const bool placed = safety_.place(i, a.node);
    assert(placed && "home nodes are distinct");
    static_cast<void>(placed);
    emit(TraceKind::place, i, a.node);
    if (tasks_left_[i] == 0 && !config_.charge_parked_after_last_task) {
      result_.agvs[i].finished_s = 0.0;
    }
  }
  policy_->start_run(*this);  // after placing the AGVs, so the policy sees where they are
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    schedule(tasks_[t].release_s, EventKind::release, 0, static_cast<std::uint32_t>(t));
  }
  constexpr std::uint64_t kWallCheckEvery = 4096;
  while (!queue_.empty() && !stop_) {
    if (queue_.peek().time_s > config_.max_sim_time_s) {
      stop_ = RunStatus::sim_time_limit;
      break;
    }
    const auto e = queue_.pop();
    const std::size_t agv = e.payload.agv;
    switch (e.payload.kind) {
      case EventKind::release: on_release(e.payload.value); break;
      case EventKind::decide: on_decide(agv); break;
      case EventKind::turn_done: on_turn_done(agv); break;
      case EventKind::clear_origin: on_clear_origin(agv, e.payload.value); break;
      case EventKind::arrive: on_arrive(agv); break;
      case EventKind::service_done: on_service_done(agv); break;
    }
    if (queue_.processed() % kWallCheckEvery == 0) {
      const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall_start;
      if (wall.count() > config_.max_wall_time_s) stop_ = RunStatus::wall_time_limit;
    }
  }
  result_.status = stop_ ? *stop_ : (all_done() ? RunStatus::completed : RunStatus::stalled);
  result_.end_s = now_s();
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    // Close open stationary spells so their energy counts.
    if (agvs_[i].activity != AgvActivity::moving) end_stationary(i);
    finish_pending(i);
    result_.total_energy_j += result_.agvs[i].energy_j;
  }
  for (const auto& c : result_.conflicts) {
    ++result_.conflicts_by_kind[static_cast<std::size_t>(c.kind)];
    result_.wait_s += c.duration_s;
  }
  result_.events = queue_.processed();
  result_.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  policy_->end_run(*this);
  return std::move(result_);
}

bool SimulationEngine::all_done() const {
  if (result_.tasks_completed != tasks_.size()) return false;
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    if (agvs_[i].node != homes_[i] || agvs_[i].activity != AgvActivity::idle) return false;
  }
  return true;
}

void SimulationEngine::on_release(std::size_t task) {
  const std::size_t agv = task_agv_[task];
  emit(TraceKind::task_release, agv, kNoNode, kNoNode, kNoAisle, static_cast<double>(task));
  agvs_[agv].queue.push_back(task);
  if (agvs_[agv].activity == AgvActivity::idle && !agvs_[agv].task) start_next_task(agv);
}

void SimulationEngine::start_next_task(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  assert(!a.queue.empty());
  end_stationary(agv);
  const std::size_t t = a.queue.front();
  a.queue.pop_front();
  a.task = t;
  a.phase = TaskPhase::to_load;
  a.goal = choose_endpoint(agv, tasks_[t].load_nodes);
  result_.tasks[t].agv = agv;
  result_.tasks[t].start_s = now_s();
  result_.tasks[t].load_node = a.goal;
  a.activity = AgvActivity::halted;  // stationary until the first move
  a.since_s = now_s();
  at_node(agv);
}

NodeIndex SimulationEngine::choose_endpoint(std::size_t agv,
                                            const std::vector<NodeIndex>& candidates) const {
  // Fewest AGVs already heading there, then the nearest in a straight line.
  const Point here = layout_->node(agvs_[agv].node).position;
  NodeIndex best = candidates.front();
  std::size_t best_claims = 0;
  double best_d = 0.0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const NodeIndex c = candidates[k];
    const auto claims = static_cast<std::size_t>(std::count_if(
        agvs_.begin(), agvs_.end(), [c](const AgvRuntime& o) { return o.goal == c; }));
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
  if (a.node != a.goal) {
    decide(agv, kNoNode);
    return;
  }
  finish_pending(agv);
  end_stationary(agv);
  const MotionConfig& m = config_.motion;
  switch (a.phase) {
    case TaskPhase::to_load:
      a.activity = AgvActivity::servicing;
      emit(TraceKind::load_begin, agv, a.node);
      schedule(now_s() + m.load_duration_s, EventKind::service_done, agv);
      break;
    case TaskPhase::loaded:
      a.activity = AgvActivity::servicing;
      emit(TraceKind::unload_begin, agv, a.node);
      schedule(now_s() + m.unload_duration_s, EventKind::service_done, agv);
      break;
    case TaskPhase::returning:
    case TaskPhase::idle:
      a.activity = AgvActivity::idle;
      a.phase = TaskPhase::idle;
      a.goal = kNoNode;
      emit(TraceKind::park, agv, a.node);
      if (!a.queue.empty()) {
        start_next_task(agv);
      } else if (tasks_left_[agv] == 0 && !config_.charge_parked_after_last_task) {
        result_.agvs[agv].finished_s = now_s();
      }
      break;
  }
  a.since_s = now_s();
}

void SimulationEngine::on_service_done(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  end_stationary(agv);
  const std::size_t t = *a.task;
  TaskRecord& rec = result_.tasks[t];
  if (a.phase == TaskPhase::to_load) {
    emit(TraceKind::load_end, agv, a.node);
    rec.pickup_s = now_s();
    a.phase = TaskPhase::loaded;
    a.payload_kg = tasks_[t].payload_kg.value_or(config_.energy.default_payload_kg);
    a.goal = choose_endpoint(agv, tasks_[t].unload_nodes);
    rec.unload_node = a.goal;
  } else {
    emit(TraceKind::unload_end, agv, a.node);
    rec.complete_s = now_s();
    ++result_.tasks_completed;
    result_.makespan_s = std::max(result_.makespan_s, now_s());
    ++result_.agvs[agv].tasks_done;
    --tasks_left_[agv];
    a.payload_kg = 0.0;
    a.task.reset();
    if (!a.queue.empty()) {
      a.activity = AgvActivity::idle;
      start_next_task(agv);
      return;
    }
    a.phase = TaskPhase::returning;
    a.goal = homes_[agv];
  }
  a.activity = AgvActivity::halted;
  a.since_s = now_s();
  at_node(agv);
}

void SimulationEngine::end_stationary(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const double dt = now_s() - a.since_s;
  a.since_s = now_s();
  if (dt <= 0.0) return;
  AgvRecord& r = result_.agvs[agv];
  switch (a.activity) {
    case AgvActivity::waiting: r.wait_s += dt; break;
    case AgvActivity::halted: r.halt_s += dt; break;
    case AgvActivity::servicing: r.service_s += dt; break;
    case AgvActivity::idle:
      r.idle_s += dt;
      if (r.finished_s) return;  // switched off at its park spot
      break;
    case AgvActivity::moving: return;
  }
  if (a.activity == AgvActivity::waiting && a.task) result_.tasks[*a.task].wait_s += dt;
  add_energy(agv, energy_.stationary_j(dt));
}

}  // namespace agvsim
