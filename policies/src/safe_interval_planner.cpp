// Safe Interval Path Planning (Phillips & Likhachev 2011) against a
// reservation table (Silver 2005), timed like the engine's moves.
#include "agvsim/policies/safe_interval_planner.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <queue>

namespace agvsim {
namespace {

// Headings are continuous; two arrivals count as the same state when their
// headings agree to this resolution (micro-radians: far below any turn).
constexpr double kHeadingKeysPerRad = 1e6;

std::int64_t heading_key(double heading_rad) {
  return std::llround(std::remainder(heading_rad, 2 * std::numbers::pi) * kHeadingKeysPerRad);
}

struct StateKey {
  NodeIndex node;
  std::uint32_t interval;
  std::int64_t heading;
  friend bool operator==(const StateKey&, const StateKey&) = default;
};

struct StateKeyHash {
  std::size_t operator()(const StateKey& k) const {
    std::size_t h = std::hash<std::uint64_t>{}((std::uint64_t{k.node} << 32) | k.interval);
    return h ^ (std::hash<std::int64_t>{}(k.heading) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
  }
};

constexpr std::uint32_t kNoState = UINT32_MAX;

// The start is in an interval of its own (see ReservationTable::standing_interval).
constexpr std::uint32_t kStandingInterval = UINT32_MAX;

struct SearchState {
  NodeIndex node = kNoNode;
  std::uint32_t interval = 0;  // index into the node's safe intervals
  TimeInterval span;           // that interval
  double heading_rad = 0.0;
  double arrive_s = 0.0;
  std::uint32_t parent = kNoState;
  double parent_depart_s = 0.0;   // decision time of the move parent -> this
  double parent_cleared_s = 0.0;  // the parent's node released by that move
  bool closed = false;
};

struct OpenEntry {
  double estimate_s;  // f = arrival + heuristic
  double arrive_s;
  std::uint32_t state;
  // Lowest estimate first; among equals the later arrival (nearer the goal).
  friend bool operator>(const OpenEntry& a, const OpenEntry& b) {
    if (a.estimate_s != b.estimate_s) return a.estimate_s > b.estimate_s;
    return a.arrive_s < b.arrive_s;
  }
};

// Earliest decision time >= t_d at which a passage padded by margin_s,
// [t_d - margin, t_d + duration + margin), meets no opposite traffic.
double earliest_passage_s(std::span<const Reservation> opposite, std::size_t agv, double t_d,
                          double duration_s, double margin_s) {
  for (const Reservation& r : opposite) {
    if (r.agv == agv || r.during.end_s <= t_d - margin_s) continue;
    if (r.during.begin_s >= t_d + duration_s + margin_s) break;  // sorted by begin
    t_d = r.during.end_s + margin_s;
  }
  return t_d;
}

std::optional<TimedPlan> trace_plan(const std::vector<SearchState>& states, std::uint32_t last) {
  std::vector<std::uint32_t> chain;
  for (std::uint32_t s = last; s != kNoState; s = states[s].parent) chain.push_back(s);
  std::reverse(chain.begin(), chain.end());
  TimedPlan plan;
  plan.steps.reserve(chain.size());
  for (std::size_t i = 0; i < chain.size(); ++i) {
    const SearchState& s = states[chain[i]];
    PlanStep step{s.node, s.arrive_s, kForever_s, kForever_s};
    if (i + 1 < chain.size()) {
      step.depart_s = states[chain[i + 1]].parent_depart_s;
      step.cleared_s = states[chain[i + 1]].parent_cleared_s;
    }
    plan.steps.push_back(step);
  }
  return plan;
}

}  // namespace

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
    : layout_(&layout), motion_(motion), config_(config), routes_(layout) {}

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
  const auto heuristic_s = [&](NodeIndex n) { return distance_m[n] / top_speed_mps; };

  // Safe intervals per node, computed on first use. From the beginning of
  // time, so a node free before the request is not cut at start_s.
  std::unordered_map<NodeIndex, std::vector<TimeInterval>> intervals;
  const auto intervals_of = [&](NodeIndex n) -> const std::vector<TimeInterval>& {
    auto it = intervals.find(n);
    if (it == intervals.end()) it = intervals.emplace(n, table.safe_intervals(n, -kForever_s, agv)).first;
    return it->second;
  };

  std::vector<SearchState> states;
  std::unordered_map<StateKey, std::uint32_t, StateKeyHash> index;
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, std::greater<>> open;
  const auto offer = [&](SearchState s) {
    const StateKey key{s.node, s.interval, heading_key(s.heading_rad)};
    const auto [it, inserted] = index.try_emplace(key, static_cast<std::uint32_t>(states.size()));
    if (inserted) {
      states.push_back(s);
    } else {
      SearchState& known = states[it->second];
      if (known.closed || known.arrive_s <= s.arrive_s) return;
      known = s;
    }
    open.push({s.arrive_s + heuristic_s(s.node), s.arrive_s, it->second});
  };

  SearchState start;
  start.node = request.start;
  start.interval = kStandingInterval;
  start.span = table.standing_interval(request.start, request.start_s, agv);
  start.heading_rad = request.heading_rad;
  start.arrive_s = request.start_s;
  offer(start);

  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    if (states[top.state].closed || top.arrive_s != states[top.state].arrive_s) continue;
    if (expansions_ >= config_.max_expansions) return std::nullopt;
    ++expansions_;
    states[top.state].closed = true;
    const SearchState s = states[top.state];
    const TimeInterval here = s.span;
    if (s.node == request.goal && here.end_s == kForever_s) return trace_plan(states, top.state);

    for (const Arc& arc : layout_->arcs_from(s.node)) {
      const auto move = timed_move(*layout_, motion_, s.node, s.heading_rad, arc.to);
      // Parallel aisles: the engine always takes the one maneuver_to picks.
      if (!move || move->maneuver.arc.aisle != arc.aisle) continue;
      if (distance_m[arc.to] == kUnreachable) continue;
      const bool one_lane = table.is_one_lane(arc.aisle);
      const auto opposite = one_lane ? table.aisle_passages(arc.aisle, arc.to)
                                     : std::span<const Reservation>{};
      const double move_s = move->turn_s + move->drive_s;
      const auto& there = intervals_of(arc.to);
      for (std::uint32_t j = 0; j < there.size(); ++j) {
        const TimeInterval iv = there[j];
        if (iv.end_s <= s.arrive_s + margin) continue;  // over before we could be there
        // The target is held from the decision on, padded by the margin.
        double depart_s = std::max(s.arrive_s, iv.begin_s + margin);
        if (one_lane) depart_s = earliest_passage_s(opposite, agv, depart_s, move_s, margin);
        const double drive_from_s = depart_s + move->turn_s;
        const double arrive_s = drive_from_s + move->drive_s;
        const double cleared_s = drive_from_s + move->clear_s;
        // Later intervals of the target only allow later departures.
        if (cleared_s + margin > here.end_s) break;
        if (depart_s - margin < iv.begin_s || arrive_s + margin > iv.end_s) continue;
        SearchState next;
        next.node = arc.to;
        next.interval = j;
        next.span = iv;
        next.heading_rad = move->maneuver.new_heading_rad;
        next.arrive_s = arrive_s;
        next.parent = top.state;
        next.parent_depart_s = depart_s;
        next.parent_cleared_s = cleared_s;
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
    if (k == 0) {
      table.reserve_standing(agv, step.node, {step.arrive_s, step.cleared_s + margin_s});
    } else {
      const TimeInterval held{plan.steps[k - 1].depart_s - margin_s, step.cleared_s + margin_s};
      all = table.reserve_node(agv, step.node, held) && all;
    }
    if (k + 1 == plan.steps.size()) break;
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
