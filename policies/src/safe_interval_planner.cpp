// Safe Interval Path Planning (Phillips & Likhachev 2011) against a
// reservation table (Silver 2005), timed like the engine's moves.
#include "agvsim/policies/safe_interval_planner.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

namespace agvsim {
namespace {

// Headings are continuous; two arrivals count as the same state when their
// headings agree to this resolution (micro-radians: far below any turn).
constexpr double kHeadingKeysPerRad = 1e6;

std::int64_t heading_key(double heading_rad) {
  return std::llround(std::remainder(heading_rad, 2 * std::numbers::pi) * kHeadingKeysPerRad);
}

constexpr std::uint32_t kNoState = UINT32_MAX;

// The start is in an interval of its own (see ReservationTable::standing_interval).
constexpr std::uint32_t kStandingInterval = UINT32_MAX;

// The earliest time t at which a hold beginning margin_s before t starts no
// earlier than begin_s: begin_s + margin_s, unless rounding makes
// (begin_s + margin_s) - margin_s fall short of begin_s (then the reservation
// would overlap the one ending at begin_s by a rounding error and be refused).
double earliest_after_s(double begin_s, double margin_s) {
  double t_s = begin_s + margin_s;
  while (t_s - margin_s < begin_s) t_s = std::nextafter(t_s, kForever_s);
  return t_s;
}

// Earliest decision time >= t_d at which a passage padded by margin_s,
// [t_d - margin, t_d + duration + margin), meets no opposite traffic.
double earliest_passage_s(std::span<const Reservation> opposite, std::size_t agv, double t_d,
                          double duration_s, double margin_s) {
  for (const Reservation& r : opposite) {
    if (r.agv == agv || r.during.end_s <= t_d - margin_s) continue;
    if (r.during.begin_s >= t_d + duration_s + margin_s) break;  // sorted by begin
    t_d = earliest_after_s(r.during.end_s, margin_s);
  }
  return t_d;
}

}  // namespace

struct SafeIntervalPlanner::Search {
  struct State {
    NodeIndex node = kNoNode;
    std::uint32_t interval = 0;  // index into the node's safe intervals
    std::int64_t heading_key = 0;
    TimeInterval span;           // that interval
    double heading_rad = 0.0;
    double arrive_s = 0.0;
    std::uint32_t parent = kNoState;
    double parent_depart_s = 0.0;   // decision time of the move parent -> this
    double parent_cleared_s = 0.0;  // the parent's node released by that move
    double moving_s = 0.0;          // turning and driving since the start
    double extra_j = 0.0;           // energy objective: moves' energy beyond standing
    bool closed = false;            // expanded, or dominated by a better label
  };
  struct OpenEntry {
    double estimate_s;  // f = cost + heuristic, in seconds
    double arrive_s;
    std::uint32_t state;
    // Lowest estimate first; among equals the later arrival (nearer the goal).
    friend bool operator>(const OpenEntry& a, const OpenEntry& b) {
      if (a.estimate_s != b.estimate_s) return a.estimate_s > b.estimate_s;
      return a.arrive_s < b.arrive_s;
    }
  };

  explicit Search(std::size_t node_count)
      : stamp(node_count, 0), intervals(node_count), node_states(node_count) {}

  // Starts a search: per-node data of earlier searches becomes stale.
  void begin() {
    states.clear();
    open.clear();
    if (++current == 0) {  // wrapped: no stamp may look current by accident
      std::fill(stamp.begin(), stamp.end(), 0);
      current = 1;
    }
  }
  // First touch of a node in this search: its safe intervals, no states yet.
  void touch(NodeIndex n, const ReservationTable& table, std::size_t agv) {
    if (stamp[n] == current) return;
    stamp[n] = current;
    // From the beginning of time, so a node free before the request is not cut at its start.
    table.safe_intervals(n, -kForever_s, agv, intervals[n]);
    node_states[n].clear();
  }

  // The plan that ends in state `last`, following the parents back.
  TimedPlan trace(std::uint32_t last) const {
    std::vector<std::uint32_t> chain;
    for (std::uint32_t s = last; s != kNoState; s = states[s].parent) chain.push_back(s);
    std::reverse(chain.begin(), chain.end());
    TimedPlan plan;
    plan.steps.reserve(chain.size());
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const State& s = states[chain[i]];
      PlanStep step{s.node, s.arrive_s, kForever_s, kForever_s};
      if (i + 1 < chain.size()) {
        step.depart_s = states[chain[i + 1]].parent_depart_s;
        step.cleared_s = states[chain[i + 1]].parent_cleared_s;
      }
      plan.steps.push_back(step);
    }
    return plan;
  }

  std::vector<State> states;
  std::vector<OpenEntry> open;  // a binary heap, lowest estimate on top
  std::vector<std::uint32_t> stamp;  // per node: the search that last touched it
  std::vector<std::vector<TimeInterval>> intervals;   // per node, valid when stamped
  std::vector<std::vector<std::uint32_t>> node_states;  // per node, valid when stamped
  std::uint32_t current = 0;
};

std::optional<TimedMove> timed_move(const Layout& layout, const MotionConfig& motion,
                                    NodeIndex at, double heading_rad, NodeIndex to) {
  const auto m = maneuver_to(layout, at, heading_rad, to);
  if (!m) return std::nullopt;
  TimedMove move;
  move.maneuver = *m;
  // The engine skips the turn event for a zero turn; the duration is 0 either way.
  move.turn_s = std::abs(m->turn_rad) > 0.0 ? turn_duration_s(motion, m->turn_rad) : 0.0;
  const double speed = cruise_speed_mps(motion, m->arc, m->reverse);
  move.drive_s = drive_duration_s(motion, m->arc.length_m, speed);
  const double gap_m = std::min(motion.following_gap_m, m->arc.length_m);
  move.clear_s = std::min(drive_duration_s(motion, gap_m, speed), move.drive_s);
  return move;
}

SafeIntervalPlanner::SafeIntervalPlanner(const Layout& layout, MotionConfig motion,
                                         SafeIntervalConfig config)
    : layout_(&layout),
      motion_(motion),
      config_(config),
      routes_(layout),
      moves_(layout.node_count()),
      search_(std::make_unique<Search>(layout.node_count())) {
  arcs_.reserve(layout.node_count());
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    const auto out = layout.arcs_from(n);
    arcs_.emplace_back(out.begin(), out.end());
  }
}

const SafeIntervalPlanner::MovesFrom& SafeIntervalPlanner::moves_from(NodeIndex node,
                                                                      double heading_rad,
                                                                      std::int64_t key) {
  std::vector<MovesFrom>& known = moves_[node];
  for (const MovesFrom& m : known) {
    if (m.heading_key == key) return m;
  }
  MovesFrom m;
  m.heading_key = key;
  for (const Arc& arc : arcs_[node]) {
    auto move = timed_move(*layout_, motion_, node, heading_rad, arc.to);
    // Parallel aisles: the engine always takes the one maneuver_to picks.
    if (move && move->maneuver.arc.aisle != arc.aisle) move.reset();
    m.new_heading_keys.push_back(move ? heading_key(move->maneuver.new_heading_rad) : 0);
    m.moves.push_back(move);
  }
  known.push_back(std::move(m));
  return known.back();
}

SafeIntervalPlanner::~SafeIntervalPlanner() = default;
SafeIntervalPlanner::SafeIntervalPlanner(SafeIntervalPlanner&&) noexcept = default;
SafeIntervalPlanner& SafeIntervalPlanner::operator=(SafeIntervalPlanner&&) noexcept = default;

const std::vector<double>& SafeIntervalPlanner::distances_to(NodeIndex goal) {
  if (const auto it = distance_cache_.find(goal); it != distance_cache_.end()) return it->second;
  if (distance_cache_.size() >= config_.heuristic_cache_goals) distance_cache_.clear();
  return distance_cache_.emplace(goal, routes_.distances_to(goal)).first->second;
}

std::optional<TimedPlan> SafeIntervalPlanner::plan(const PlanRequest& request,
                                                   const ReservationTable& table) {
  expansions_ = 0;
  const double margin = config_.safety_margin_s;
  const std::size_t agv = request.agv;
  const std::vector<double>& distance_m = distances_to(request.goal);
  if (distance_m.at(request.start) == kUnreachable) return std::nullopt;
  // No AGV drives faster than this, so distance / speed never overestimates.
  const double top_speed_mps = std::max(motion_.max_speed_mps, motion_.max_reverse_speed_mps);
  // Cost = arrival + moving_weight * time in motion; each second still to
  // drive adds at least 1 + moving_weight, so the heuristic stays consistent.
  const double weight = config_.moving_weight;
  //
  // Energy objective: cost = (P_stop + time weight) * elapsed + the moves'
  // energy beyond standing. A metre costs at least drive_j(1 m) at the top
  // speed (both presets draw more at a lower speed, and kinetic energy only
  // adds) plus the time weight's share, so that heuristic is consistent too.
  const std::optional<PlanEnergy>& energy = request.energy;
  const double standing_w =
      energy ? energy->model.stationary_power_w() + energy->time_weight_j_per_s : 0.0;
  double metre_j = 0.0;
  if (energy) {
    metre_j = kForever_s;
    for (const double v : {motion_.max_speed_mps, motion_.max_reverse_speed_mps}) {
      if (v > 0.0) {
        metre_j = std::min(metre_j, energy->model.drive_j(1.0, v, energy->payload_kg, false) +
                                        energy->time_weight_j_per_s / v);
      }
    }
  }
  const auto heuristic_s = [&](NodeIndex n) {
    return energy ? metre_j * distance_m[n] : (1.0 + weight) * distance_m[n] / top_speed_mps;
  };
  const double start_s = request.start_s;
  const auto cost_s = [&](const Search::State& st) {
    return energy ? standing_w * (st.arrive_s - start_s) + st.extra_j
                  : st.arrive_s + weight * st.moving_s;
  };
  // A move's energy beyond standing still for as long, as the engine books it
  // (core/src/simulation_moves.cpp).
  const bool accelerate = motion_.acceleration_mps2 > 0.0;
  const auto move_extra_j = [&](const TimedMove& m) {
    if (!energy) return 0.0;
    const double turn_j =
        m.turn_s > 0.0 ? energy->model.turn_j(m.maneuver.turn_rad, motion_.max_turn_rate_radps,
                                              energy->payload_kg)
                       : 0.0;
    const double speed = cruise_speed_mps(motion_, m.maneuver.arc, m.maneuver.reverse);
    const double drive_j = energy->model.drive_j(m.maneuver.arc.length_m, speed, energy->payload_kg, accelerate);
    return turn_j + drive_j - energy->model.stationary_power_w() * (m.turn_s + m.drive_s);
  };

  Search& search = *search_;
  using State = Search::State;
  search.begin();
  const auto push_open = [&](std::uint32_t id) {
    const State& st = search.states[id];
    search.open.push_back({cost_s(st) + heuristic_s(st.node), st.arrive_s, id});
    std::push_heap(search.open.begin(), search.open.end(), std::greater<>{});
  };
  // K dominates L when it is there no later and has moved no longer: K can
  // wait until L's arrival and then do whatever L does, at no higher cost.
  const auto dominates = [&](const State& k, const State& l) {
    if (energy) return k.arrive_s <= l.arrive_s && k.extra_j <= l.extra_j;
    return k.arrive_s <= l.arrive_s && (weight == 0.0 || k.moving_s <= l.moving_s);
  };
  const auto offer = [&](const State& s) {
    // Labels per (node, interval, heading) that no other label dominates;
    // with moving_weight 0 that is the one earliest arrival (plain SIPP).
    auto& here = search.node_states[s.node];
    for (const std::uint32_t id : here) {
      const State& known = search.states[id];
      if (known.interval != s.interval || known.heading_key != s.heading_key) continue;
      if (dominates(known, s)) return;
    }
    for (const std::uint32_t id : here) {
      State& known = search.states[id];
      if (known.interval == s.interval && known.heading_key == s.heading_key && !known.closed &&
          dominates(s, known)) {
        known.closed = true;  // never expanded: s does better
      }
    }
    const auto id = static_cast<std::uint32_t>(search.states.size());
    search.states.push_back(s);
    here.push_back(id);
    push_open(id);
  };

  search.touch(request.start, table, agv);
  State start;
  start.node = request.start;
  start.interval = kStandingInterval;
  start.heading_key = heading_key(request.heading_rad);
  start.span = request.stand_until_leaving
                   ? TimeInterval{request.start_s, kForever_s}
                   : table.standing_interval(request.start, request.start_s, agv);
  start.heading_rad = request.heading_rad;
  start.arrive_s = request.start_s;
  offer(start);

  while (!search.open.empty()) {
    std::pop_heap(search.open.begin(), search.open.end(), std::greater<>{});
    const Search::OpenEntry top = search.open.back();
    search.open.pop_back();
    if (search.states[top.state].closed) continue;
    if (expansions_ >= config_.max_expansions) return std::nullopt;
    ++expansions_;
    search.states[top.state].closed = true;
    const State s = search.states[top.state];
    const TimeInterval here = s.span;
    // The goal must stay free for the hold (forever: kForever_s + x is kForever_s).
    if (s.node == request.goal) {
      if (here.end_s >= s.arrive_s + request.goal_hold_s + margin) {
        TimedPlan plan = search.trace(top.state);
        plan.goal_held_until_s = s.arrive_s + request.goal_hold_s;
        plan.goal_heading_rad = s.heading_rad;
        if (energy) plan.cost_j = cost_s(s);
        return plan;
      }
      continue;  // the engine starts the service on arrival: no passing through
    }

    const MovesFrom& out = moves_from(s.node, s.heading_rad, s.heading_key);
    const std::vector<Arc>& arcs = arcs_[s.node];
    for (std::size_t a = 0; a < arcs.size(); ++a) {
      const Arc& arc = arcs[a];
      const auto& move = out.moves[a];
      if (!move || distance_m[arc.to] == kUnreachable) continue;
      const bool one_lane = table.is_one_lane(arc.aisle);
      const auto opposite = one_lane ? table.aisle_passages(arc.aisle, arc.to)
                                     : std::span<const Reservation>{};
      const double move_s = move->turn_s + move->drive_s;
      const double extra_j = move_extra_j(*move);
      search.touch(arc.to, table, agv);
      const std::vector<TimeInterval>& there = search.intervals[arc.to];
      for (std::uint32_t j = 0; j < there.size(); ++j) {
        const TimeInterval iv = there[j];
        if (iv.end_s <= s.arrive_s + margin) continue;  // over before we could be there
        // The target is held from the decision on, padded by the margin.
        double depart_s = std::max(s.arrive_s, earliest_after_s(iv.begin_s, margin));
        if (one_lane) depart_s = earliest_passage_s(opposite, agv, depart_s, move_s, margin);
        const double drive_from_s = depart_s + move->turn_s;
        const double arrive_s = drive_from_s + move->drive_s;
        const double cleared_s = drive_from_s + move->clear_s;
        // Later intervals of the target only allow later departures.
        if (cleared_s + margin > here.end_s) break;
        if (depart_s - margin < iv.begin_s || arrive_s + margin > iv.end_s) continue;
        State next;
        next.node = arc.to;
        next.interval = j;
        next.heading_key = out.new_heading_keys[a];
        next.span = iv;
        next.heading_rad = move->maneuver.new_heading_rad;
        next.arrive_s = arrive_s;
        next.parent = top.state;
        next.parent_depart_s = depart_s;
        next.parent_cleared_s = cleared_s;
        next.moving_s = s.moving_s + move_s;
        next.extra_j = s.extra_j + extra_j;
        offer(next);
      }
    }
  }
  return std::nullopt;
}

bool reserve_plan(ReservationTable& table, const Layout& layout, const TimedPlan& plan,
                  std::size_t agv, double margin_s) {
  bool all = true;
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const PlanStep& step = plan.steps[k];
    const bool goal = k + 1 == plan.steps.size();
    const double released_s = goal ? plan.goal_held_until_s : step.cleared_s;
    if (k == 0) {
      table.reserve_standing(agv, step.node, {step.arrive_s, released_s + margin_s});
    } else {
      const TimeInterval held{plan.steps[k - 1].depart_s - margin_s, released_s + margin_s};
      all = table.reserve_node(agv, step.node, held) && all;
    }
    if (goal) break;
    const PlanStep& next = plan.steps[k + 1];
    const auto arc = layout.arc_between(step.node, next.node);
    assert(arc && "consecutive plan steps are joined by an aisle");
    if (!arc) return false;
    all = table.reserve_aisle(agv, arc->aisle, step.node,
                              {step.depart_s - margin_s, next.arrive_s + margin_s}) && all;
  }
  return all;
}

}  // namespace agvsim
