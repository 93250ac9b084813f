#include "simulation_engine.hpp"

#include "agvsim/core/capacity_lower_bound.hpp"
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/turn_aware_lower_bound.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace agvsim {
namespace {
int priority_of(EventKind kind) { return static_cast<int>(kind); }

std::vector<NodeIndex> sorted_by_id(const Layout& layout, std::vector<NodeIndex> nodes) {
  std::sort(nodes.begin(), nodes.end(),
            [&](NodeIndex a, NodeIndex b) { return layout.node(a).id < layout.node(b).id; });
  return nodes;
}
}  // namespace

SimulationEngine::SimulationEngine(const Layout& layout, std::vector<Task> tasks,
                                   SimulationConfig config, RoutingPolicy& policy,
                                   std::unique_ptr<DeadlockResolver> resolver,
                                   std::unique_ptr<Dispatcher> dispatcher)
    : layout_(&layout),
      tasks_(std::move(tasks)),
      config_(std::move(config)),
      policy_(&policy),
      resolver_(resolver ? std::move(resolver) : make_default_resolver()),
      dispatcher_(dispatcher ? std::move(dispatcher) : make_dispatcher("fixed")),
      energy_(config_.energy),
      safety_(layout, config_.zones),
      cul_de_sacs_(find_cul_de_sacs(layout)),
      stock_(layout, config_.stock),
      distances_(layout),
      trip_energy_(layout, config_.motion, energy_) {
  const std::size_t fleet = config_.agv_count ? config_.agv_count : fleet_size_for(tasks_);
  homes_ = home_nodes_for(layout, tasks_, fleet, config_.start_nodes);
  parks_ = SpotPool(sorted_by_id(layout, layout.nodes_of_kind(NodeKind::park)));
  chargers_ = SpotPool(sorted_by_id(layout, layout.nodes_of_kind(NodeKind::charger)));
  repairs_ = SpotPool(sorted_by_id(layout, layout.nodes_of_kind(NodeKind::repair)));
  if (config_.idle == IdleRule::home) {
    // Nobody else rests there. (A home that is no park spot, on a layout
    // without any, is never chosen as a resting place.)
    for (std::size_t i = 0; i < fleet; ++i) {
      if (parks_.contains(homes_[i])) parks_.claim(homes_[i], i);
    }
  }
  agvs_.resize(fleet);
  tasks_left_.assign(fleet, 0);
  result_.agvs.resize(fleet);
  result_.tasks.resize(tasks_.size());
  result_.dispatcher = std::string(dispatcher_->name());
  result_.shift_s = config_.shift_s;
  order_state_.assign(tasks_.size(), OrderState::unreleased);
  outstanding_ = tasks_.size();
  const bool fixed = dispatcher_->uses_fixed_agv();
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    const Task& task = tasks_[t];
    if (task.load_nodes.empty() || task.unload_nodes.empty()) {
      throw std::invalid_argument("task '" + task.id + "' has no load or unload node");
    }
    const std::size_t agv = task.agv.value_or(t % fleet);
    if (fixed && agv >= fleet) {
      throw std::invalid_argument("task '" + task.id + "' is fixed to AGV " +
                                  std::to_string(agv + 1) + " but the fleet has " +
                                  std::to_string(fleet));
    }
    fixed_agv_.push_back(agv % fleet);
    ++tasks_left_[agv % fleet];
    result_.tasks[t].task = t;
    result_.tasks[t].release_s = task.release_s;
  }
  const BatteryConfig& b = config_.battery;
  if (b.capacity_j <= 0.0 || b.charge_power_w <= 0.0) {
    throw std::invalid_argument("battery capacity and charge power must be positive");
  }
  if (!(b.low_soc < b.target_soc && b.target_soc < 1.0 && b.cc_until_soc < 1.0)) {
    throw std::invalid_argument("battery thresholds must satisfy low_soc < target_soc < 1 and cc_until_soc < 1");
  }
  for (std::size_t i = 0; i < fleet; ++i) failure_streams_.emplace_back(config_.seed, i);
  // Refuses, before anything runs, a task no AGV route can serve; the
  // bounds themselves are computed when the run ends (nothing reads them before).
  check_tasks_reachable(*layout_, tasks_, homes_, fixed);
}

AgvSnapshot SimulationEngine::agv(std::size_t index) const {
  const AgvRuntime& a = agvs_.at(index);
  const AgvMotion& m = a.motion;
  const NodeIndex waiting_to = a.status.activity == AgvActivity::waiting ? a.wait.waiting_to : kNoNode;
  return AgvSnapshot{m.node, m.move ? m.move->arc.to : kNoNode, m.heading_rad, a.status.activity,
                     a.work.phase, a.work.goal, waiting_to};
}

std::optional<std::size_t> SimulationEngine::node_holder(NodeIndex node) const {
  return safety_.holder(node);
}

bool SimulationEngine::lane_open(std::size_t agv, NodeIndex to) const {
  const auto arc = layout_->arc_between(agvs_.at(agv).motion.node, to);
  if (!arc) return false;
  const auto refusal = safety_.check(agv, agvs_[agv].motion.node, *arc);
  // A zone that would refuse even with the node free closes the lane too.
  return (!refusal || refusal->aisle == kNoAisle) && !safety_.zone_refusal(agv, agvs_[agv].motion.node, *arc);
}

bool SimulationEngine::can_move(std::size_t agv, NodeIndex to) const {
  const auto arc = layout_->arc_between(agvs_.at(agv).motion.node, to);
  return arc && !entry_refusal(agv, agvs_[agv].motion.node, *arc);
}

void SimulationEngine::schedule(double time_s, EventKind kind, std::size_t agv,
                                std::uint32_t value) {
  if (kind == EventKind::failure) ++failures_queued_;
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
  // A task's energy is the energy of its phases: while the AGV holds an
  // order it is on the way to load or loaded, never idle or returning.
  assert(!a.work.task || a.work.phase == TaskPhase::to_load || a.work.phase == TaskPhase::loaded);
  r.energy_j += energy_j;
  r.energy_by_phase_j[static_cast<std::size_t>(a.work.phase)] += energy_j;
  if (a.work.task) result_.tasks[*a.work.task].energy_j += energy_j;
  // On a charger the charger supplies the AGV's own draw.
  if (a.status.activity == AgvActivity::charging) return;
  a.power.soc_j -= energy_j;
  if (a.power.soc_j <= 0.0) {
    a.power.soc_j = 0.0;
    a.power.flat = true;
  }
}

double SimulationEngine::end_time_s() const {
  return config_.shift_s ? *config_.shift_s : config_.max_sim_time_s;
}

RunResult SimulationEngine::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    AgvRuntime& a = agvs_[i];
    a.motion.node = homes_[i];
    a.power.soc_j = config_.battery.initial_soc * config_.battery.capacity_j;
    a.status.state = AgvState::parked;
    result_.agvs[i].home_node = homes_[i];
    // Park spots are spurs: start facing the way out, so leaving needs no turn.
    a.motion.heading_rad = start_heading_rad(*layout_, a.motion.node);
    const bool placed = safety_.place(i, a.motion.node);
    assert(placed && "home nodes are distinct");
    static_cast<void>(placed);
    emit(TraceKind::place, i, a.motion.node);
    if (no_more_work(i) && !config_.charge_parked_after_last_task) result_.agvs[i].finished_s = 0.0;
    if (config_.breakdowns.mtbf_s > 0.0) {
      schedule(failure_streams_[i].next_gap_s(config_.breakdowns.mtbf_s), EventKind::failure, i);
    }
  }
  for (NodeIndex n = 0; n < layout_->node_count(); ++n) {
    if (stock_.tracks(n)) result_.rack_fill.push_back({0.0, n, stock_.fill(n)});
  }
  policy_->start_run(*this);  // after placing the AGVs, so the policy sees where they are
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    schedule(tasks_[t].release_s, EventKind::release, 0, static_cast<std::uint32_t>(t));
  }
  schedule(0.0, EventKind::sample, 0);
  const double end_s = end_time_s();
  constexpr std::uint64_t kWallCheckEvery = 4096;
  while (!queue_.empty() && !stop_) {
    if (queue_.peek().time_s > end_s) {
      stop_ = config_.shift_s ? RunStatus::shift_end : RunStatus::sim_time_limit;
      break;
    }
    // Alone in the queue, the sample ends the run (end_out_of_events: a
    // gridlock if work is undone), unless it still has an AGV to act on:
    // one parked below low_soc (from the start, say) goes to charge at a sample.
    if (queue_.size() == 1 && queue_.peek().payload.kind == EventKind::sample && !sample_would_act() &&
        end_out_of_events()) {
      break;
    }
    // Tasks done and every AGV at rest: what is left beside the sample are
    // failures due to strike idle AGVs (every AGV has one while it is not
    // switched off). Each would break one down, repair it and draw the next,
    // until the time limit (issue 18): a run of fixed tasks ends here, as it
    // would without breakdowns. A shift runs its clock out anyway.
    if (!config_.shift_s && failures_queued_ > 0 && queue_.size() == failures_queued_ + 1 && all_done() &&
        !sample_would_act()) {
      break;
    }
    const auto e = queue_.pop();
    const std::size_t agv = e.payload.agv;
    switch (e.payload.kind) {
      case EventKind::release: on_release(e.payload.value); break;
      case EventKind::dispatch: on_dispatch(); break;
      case EventKind::decide: on_decide(agv); break;
      case EventKind::turn_done: on_turn_done(agv); break;
      case EventKind::clear_origin: on_clear_origin(agv, e.payload.value); break;
      case EventKind::arrive: on_arrive(agv); break;
      case EventKind::service_done: on_service_done(agv); break;
      case EventKind::charge_done: on_charge_done(agv); break;
      case EventKind::failure:
        --failures_queued_;
        on_failure(agv);
        break;
      case EventKind::technician_done: on_technician_done(agv); break;
      case EventKind::repair_done: on_repair_done(agv); break;
      case EventKind::sample: on_sample(); break;
    }
    if (queue_.processed() % kWallCheckEvery == 0) {
      const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall_start;
      if (wall.count() > config_.max_wall_time_s) stop_ = RunStatus::wall_time_limit;
    }
  }
  if (stop_ == RunStatus::shift_end) {
    // The clock runs to the shift's end: AGVs stood (and drew power) until then.
    queue_.advance_to(end_s);
  }
  result_.status = stop_ ? *stop_ : (all_done() ? RunStatus::completed : RunStatus::stalled);
  result_.end_s = now_s();
  for (std::size_t i = 0; i < agvs_.size(); ++i) {
    // Everything up to end_s is booked, as agv_states count it: a move cut
    // off by the end up to where it got, open stationary spells (an open
    // wait with its conflict) up to end_s.
    if (agvs_[i].status.activity == AgvActivity::moving) {
      // The policy's last step is reported as before (without the part of
      // the move cut off), so that training is not changed by the booking.
      finish_pending(i);
      book_partial_move(i);
    } else {
      end_stationary(i);
    }
    close_state(i);
    finish_pending(i);
    result_.total_energy_j += result_.agvs[i].energy_j;
    result_.agvs[i].final_soc = current_soc(i);
    if (const auto open = agvs_[i].power.charge) {
      // A visit not over: it ends with the run, at the charge reached by then
      // (still queued: never plugged in, so it starts there too), not at 0.
      ChargeRecord& c = result_.charges[*open];
      c.soc_end = result_.agvs[i].final_soc;
      if (!c.start_s) c.soc_start = c.soc_end;
    }
  }
  for (std::size_t t = 0; t < tasks_.size(); ++t) {
    // Released and never given to an AGV: it has waited for one until the end.
    if (order_state_[t] == OrderState::waiting) {
      result_.tasks[t].dispatch_wait_s = result_.end_s - result_.tasks[t].release_s;
    }
  }
  for (const auto& c : result_.conflicts) {
    ++result_.conflicts_by_kind[static_cast<std::size_t>(c.kind)];
    result_.wait_s += c.duration_s;
  }
  result_.events = queue_.processed();
  result_.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  // Outside wall_s, as when the constructor computed them.
  const bool fixed = dispatcher_->uses_fixed_agv();
  // Only the paper's rule sends an AGV back to its own spot after its tasks.
  const ChainEnd end = config_.idle == IdleRule::home ? ChainEnd::home : ChainEnd::last_unload;
  result_.energy_lower_bound_j =
      fixed ? energy_lower_bound_j(*layout_, tasks_, homes_, config_.motion, energy_, end)
            : order_energy_lower_bound_j(*layout_, tasks_, config_.motion, energy_);
  if (config_.tight_lower_bound) {
    result_.energy_lower_bound_tight_j =
        fixed ? turn_aware_energy_lower_bound_j(*layout_, tasks_, homes_, config_.motion, energy_, end)
              : turn_aware_order_energy_lower_bound_j(*layout_, tasks_, config_.motion, energy_);
    if (fixed) {
      result_.energy_lower_bound_capacity_j = capacity_energy_lower_bound_j(
          *layout_, tasks_, homes_, config_.motion, energy_, {}, result_.energy_lower_bound_tight_j, end);
    }
  }
  policy_->end_run(*this);
  return std::move(result_);
}

bool SimulationEngine::all_done() const {
  if (orders_finished_ != tasks_.size()) return false;
  for (const AgvRuntime& a : agvs_) {
    if (a.status.activity == AgvActivity::flat) continue;  // at rest for good (its order, if any, is unfinished)
    if (a.status.activity != AgvActivity::idle || a.work.goal != kNoNode) return false;
  }
  return true;
}

bool SimulationEngine::no_more_work(std::size_t agv) const {
  return dispatcher_->uses_fixed_agv() ? tasks_left_[agv] == 0 : outstanding_ == 0;
}

void SimulationEngine::end_stationary(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  const double dt = now_s() - a.status.since_s;
  a.status.since_s = now_s();
  if (dt <= 0.0) return;
  AgvRecord& r = result_.agvs[agv];
  TaskRecord* order = a.work.task ? &result_.tasks[*a.work.task] : nullptr;
  // Each activity's seconds go to exactly one AgvRecord field (and one part
  // of the order's lead time), as set_activity maps it to one AgvState.
  switch (a.status.activity) {
    case AgvActivity::waiting: {
      assert(a.wait.open_conflict && "every wait belongs to a conflict");
      r.wait_s += dt;
      if (a.wait.open_conflict) result_.conflicts[*a.wait.open_conflict].duration_s += dt;
      if (order) {
        order->wait_s += dt;
        const bool at_door = a.wait.waiting_to == a.work.goal && a.work.goal != kNoNode &&
                             layout_->node(a.work.goal).kind == NodeKind::door;
        if (at_door) order->door_wait_s += dt;
      }
      break;
    }
    case AgvActivity::halted:
      r.halt_s += dt;
      if (order) order->other_s += dt;
      break;
    case AgvActivity::broken:
      r.broken_s += dt;
      if (order) order->other_s += dt;
      break;
    case AgvActivity::servicing:
      r.service_s += dt;
      if (order) order->service_s += dt;
      break;
    case AgvActivity::idle:
      assert(!order && "an AGV with an order is never idle");
      r.idle_s += dt;
      if (r.finished_s) return;  // switched off at its park spot
      break;
    case AgvActivity::charging: assert(!order); break;
    case AgvActivity::flat:
      if (order) order->other_s += dt;  // the order stands still with it
      return;                           // nothing left to draw from
    case AgvActivity::moving: return;
  }
  add_energy(agv, energy_.stationary_j(dt));
}

void SimulationEngine::set_activity(std::size_t agv, AgvActivity activity) {
  // The spell ends with the state, so the seconds end_stationary books and
  // those close_state books are the same seconds.
  end_stationary(agv);
  close_state(agv);
  AgvRuntime& a = agvs_[agv];
  assert((activity == AgvActivity::waiting || a.status.activity != AgvActivity::waiting ||
          !a.wait.open_conflict) && "a wait ends through end_wait");
  a.status.activity = activity;
  switch (activity) {
    case AgvActivity::moving:
      a.status.state = a.work.phase == TaskPhase::loaded ? AgvState::loaded : AgvState::moving;
      break;
    case AgvActivity::waiting: a.status.state = AgvState::blocked; break;
    case AgvActivity::halted: a.status.state = AgvState::halted; break;
    case AgvActivity::servicing: a.status.state = AgvState::servicing; break;
    case AgvActivity::charging: a.status.state = AgvState::charging; break;
    case AgvActivity::broken: a.status.state = AgvState::broken; break;
    case AgvActivity::flat: a.status.state = AgvState::flat; break;
    case AgvActivity::idle:
      a.status.state =
          layout_->node(a.motion.node).kind == NodeKind::park ? AgvState::parked : AgvState::idle;
      break;
  }
}

void SimulationEngine::close_state(std::size_t agv) {
  AgvRuntime& a = agvs_[agv];
  result_.agvs[agv].state_s[static_cast<std::size_t>(a.status.state)] += now_s() - a.status.state_since_s;
  a.status.state_since_s = now_s();
}

}  // namespace agvsim
