#include "agvsim/core/deadlock.hpp"

#include "agvsim/core/motion.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <algorithm>
#include <cassert>
#include <fmt/format.h>
#include <functional>
#include <queue>
#include <set>

namespace agvsim {
namespace {

// What stands on a node, as far as clearing the way goes.
enum class Occupant : std::uint8_t {
  none,
  pushable,   // an AGV standing outside the cycle: it can be asked to move
  temporary,  // driving, loading, charging or under repair: it will leave, not now
  fixed,      // a flat battery: it never moves again
};

Occupant occupant_kind(AgvActivity activity) {
  switch (activity) {
    case AgvActivity::idle:
    case AgvActivity::waiting:
    case AgvActivity::halted: return Occupant::pushable;
    case AgvActivity::moving:
    case AgvActivity::servicing:
    case AgvActivity::charging:
    case AgvActivity::broken: return Occupant::temporary;
    case AgvActivity::flat: return Occupant::fixed;
  }
  return Occupant::fixed;
}

bool is_bay(NodeKind kind) { return kind == NodeKind::halt || kind == NodeKind::park; }

std::string agv_list(const std::vector<std::size_t>& agvs) {
  std::string out;
  for (std::size_t a : agvs) out += fmt::format("{}{}", out.empty() ? "" : ", ", a + 1);
  return out;
}

// One search for a way out of the cycle, for one mover and what it may push.
class ClearingSearch {
  struct Candidate {
    double score_m = 0.0;  // length plus the refuge's penalty
    double length_m = 0.0;
    std::vector<NodeIndex> path;
  };

 public:
  ClearingSearch(const WorldView& world, const ClearingResolverConfig& config,
                 const std::vector<std::size_t>& cycle, bool without_others)
      : world_(world), layout_(world.layout()), config_(config), without_others_(without_others),
        in_cycle_(world.agv_count(), 0), moved_(world.agv_count(), 0) {
    for (std::size_t c : cycle) in_cycle_[c] = 1;
  }

  // The moves that take `agv` from its node to a refuge: the AGVs it pushes
  // first, itself last. `blocked` nodes may not be entered, `not_refuge`
  // nodes may be crossed but not stopped at. Empty when there is none.
  std::vector<ClearingMove> clear(std::size_t agv, const std::vector<char>& blocked,
                                  const std::vector<char>& not_refuge, std::size_t pushes_left,
                                  double& cost_m, bool cheapest = false) {
    const NodeIndex start = world_.agv(agv).node;
    std::vector<ClearingMove> best;
    double best_m = kUnreachable;
    for (const Candidate& c : refuge_candidates(agv, start, blocked, not_refuge, pushes_left > 0)) {
      double total_m = 0.0;
      auto moves = push_along(agv, start, c, blocked, not_refuge, pushes_left, total_m);
      if (cheapest) {  // each candidate starts from the world as it is
        for (const ClearingMove& m : moves) moved_[m.agv] = 0;
      }
      if (moves.empty() || total_m >= best_m) continue;
      best = std::move(moves);
      best_m = total_m;
      // Deeper in a chain the first workable refuge will do: the search
      // branches at every push.
      if (!cheapest) break;
    }
    cost_m = best_m;
    return best;
  }

 private:
  // The AGV standing on `node` that would have to make way (not `self`),
  // given that it can be pushed; nullopt when the node is free.
  std::optional<std::size_t> standing_holder(NodeIndex node, std::size_t self) const {
    if (without_others_) return std::nullopt;
    const auto h = holder(node);
    if (!h || *h == self) return std::nullopt;
    return h;
  }

  std::optional<std::size_t> holder(NodeIndex node) const {
    const auto h = world_.node_holder(node);
    if (h && moved_[*h]) return std::nullopt;
    return h;
  }

  // The AGVs standing on the candidate's path are pushed first, the
  // farthest first: each must reach a refuge off the path without crossing
  // the part behind it. Then the mover drives the path.
  std::vector<ClearingMove> push_along(std::size_t agv, NodeIndex start, const Candidate& c,
                                       const std::vector<char>& blocked,
                                       const std::vector<char>& not_refuge, std::size_t pushes_left,
                                       double& total_m) {
    std::vector<ClearingMove> moves;
    total_m = c.score_m;
    std::vector<char> taken = not_refuge;
    for (NodeIndex n : c.path) taken[n] = 1;
    taken[start] = 1;
    // Undone when this candidate fails, so the next one starts from the world.
    const auto undo = [&] {
      for (const ClearingMove& m : moves) moved_[m.agv] = 0;
      return std::vector<ClearingMove>{};
    };
    for (std::size_t j = c.path.size(); j-- > 0;) {
      const auto holder = standing_holder(c.path[j], agv);
      if (!holder) continue;
      if (pushes_left == 0) return undo();
      std::vector<char> behind = blocked;
      behind[start] = 1;
      for (std::size_t k = 0; k < j; ++k) behind[c.path[k]] = 1;
      for (const ClearingMove& m : moves) behind[m.path.back()] = 1;
      double sub_m = 0.0;
      auto sub = clear(*holder, behind, taken, pushes_left - 1, sub_m);
      if (sub.empty()) return undo();
      for (const ClearingMove& m : sub) {
        taken[m.path.back()] = 1;
        moved_[m.agv] = 1;
      }
      total_m += sub_m;
      moves.insert(moves.end(), sub.begin(), sub.end());
    }
    moves.push_back(ClearingMove{agv, c.path});
    return moves;
  }

  // May a mover enter `node` on its way (pushing its holder if need be)?
  bool passable(NodeIndex node, std::size_t self, bool may_push) const {
    const auto h = holder(node);
    if (!h || *h == self) return true;
    if (in_cycle_[*h]) return false;
    const Occupant kind = occupant_kind(world_.agv(*h).activity);
    if (without_others_) return kind != Occupant::fixed;
    return may_push && kind == Occupant::pushable;
  }

  bool free_to_stop(NodeIndex node, std::size_t self) const {
    const auto h = holder(node);
    if (!h || *h == self) return true;
    return without_others_ && !in_cycle_[*h] &&
           occupant_kind(world_.agv(*h).activity) != Occupant::fixed;
  }

  // Dijkstra from the mover's node over the nodes it may pass, by metres; the
  // few best refuges, cheapest first (the later ones let a failed push
  // backtrack).
  std::vector<Candidate> refuge_candidates(std::size_t agv, NodeIndex start,
                                           const std::vector<char>& blocked,
                                           const std::vector<char>& not_refuge, bool may_push) const {
    constexpr std::size_t kCandidates = 4;
    const std::size_t n_nodes = layout_.node_count();
    std::vector<double> dist(n_nodes, kUnreachable);
    std::vector<NodeIndex> parent(n_nodes, kNoNode);
    using Entry = std::pair<double, NodeIndex>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    dist[start] = 0.0;
    open.emplace(0.0, start);
    std::vector<Candidate> found;
    while (!open.empty()) {
      const auto [d, n] = open.top();
      open.pop();
      if (d > dist[n]) continue;
      if (found.size() == kCandidates && d > found.back().score_m) break;
      if (n != start && !not_refuge[n] && free_to_stop(n, agv)) {
        Candidate c;
        c.length_m = d;
        c.score_m = d + (is_bay(layout_.node(n).kind) ? 0.0 : config_.aisle_refuge_penalty_m);
        for (NodeIndex x = n; x != start; x = parent[x]) c.path.push_back(x);
        std::reverse(c.path.begin(), c.path.end());
        found.push_back(std::move(c));
        std::sort(found.begin(), found.end(),
                  [](const Candidate& a, const Candidate& b) { return a.score_m < b.score_m; });
        if (found.size() > kCandidates) found.pop_back();
      }
      for (const Arc& arc : layout_.arcs_from(n)) {
        const NodeIndex m = arc.to;
        const double dm = d + arc.length_m;
        if (blocked[m] || dm >= dist[m] || dm > config_.max_clearing_m) continue;
        if (!passable(m, agv, may_push)) continue;
        // The first arc must be drivable now (no opposite traffic on it).
        if (n == start && !without_others_ && !world_.lane_open(agv, m)) continue;
        dist[m] = dm;
        parent[m] = n;
        open.emplace(dm, m);
      }
    }
    return found;
  }

  const WorldView& world_;
  const Layout& layout_;
  const ClearingResolverConfig& config_;
  bool without_others_;
  std::vector<char> in_cycle_;
  // AGVs a plan under construction already sends to a refuge: their nodes
  // count as free for the rest of it (their refuges are blocked instead).
  std::vector<char> moved_;
};

// The nodes of an AGV's shortest way from where it stands to its goal (just
// its node when it has none).
std::vector<NodeIndex> way_of(const WorldView& world, RoutePlanner& planner, std::size_t agv) {
  const AgvSnapshot a = world.agv(agv);
  if (a.goal == kNoNode || a.goal == a.node) return {a.node};
  Route r = planner.shortest_route(a.node, a.goal);
  if (!r.found()) return {a.node};
  return std::move(r.nodes);
}

}  // namespace

std::optional<Resolution> rotation_of(const std::vector<std::size_t>& cycle, const WorldView& world) {
  const Layout& layout = world.layout();
  const MotionConfig& motion = world.motion();
  Resolution r;
  r.kind = ResolutionKind::rotate;
  std::vector<Maneuver> moves;
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    const AgvSnapshot a = world.agv(cycle[i]);
    const AgvSnapshot next = world.agv(cycle[(i + 1) % cycle.size()]);
    if (a.activity != AgvActivity::waiting || next.activity != AgvActivity::waiting) return std::nullopt;
    if (a.waiting_to != next.node) return std::nullopt;
    const auto m = maneuver_to(layout, a.node, a.heading_rad, a.waiting_to);
    if (!m || !world.lane_open(cycle[i], a.waiting_to)) return std::nullopt;
    moves.push_back(*m);
    r.moves.push_back(ClearingMove{cycle[i], {a.waiting_to}});
    r.cost_m += m->arc.length_m;
  }
  // Two of them on one one-lane aisle in opposite directions would meet head-on.
  for (std::size_t i = 0; i < moves.size(); ++i) {
    for (std::size_t j = i + 1; j < moves.size(); ++j) {
      if (moves[i].arc.aisle == moves[j].arc.aisle && layout.aisle(moves[i].arc.aisle).lanes <= 1) {
        return std::nullopt;
      }
    }
  }
  // All start at once, each turning first: every AGV must reach the next
  // one's node no sooner than that one has left it by the following gap.
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const Maneuver& mine = moves[i];
    const Maneuver& next = moves[(i + 1) % moves.size()];
    const double my_speed = cruise_speed_mps(motion, mine.arc, mine.reverse);
    const double next_speed = cruise_speed_mps(motion, next.arc, next.reverse);
    const double arrive_s = turn_duration_s(motion, mine.turn_rad) +
                            drive_duration_s(motion, mine.arc.length_m, my_speed);
    const double gap_m = std::min(motion.following_gap_m, next.arc.length_m);
    const double cleared_s = turn_duration_s(motion, next.turn_rad) +
                             drive_duration_s(motion, gap_m, next_speed);
    if (arrive_s < cleared_s) return std::nullopt;
  }
  r.why = fmt::format("rotation of AGVs {}", agv_list(cycle));
  return r;
}

std::vector<NodeIndex> ClearingResolver::remembered_refuges(const std::vector<std::size_t>& members,
                                                            double now_s) const {
  std::vector<NodeIndex> out;
  for (const Remembered& m : memory_) {
    if (m.members == members && now_s - m.time_s <= config_.memory_s) out.push_back(m.refuge);
  }
  return out;
}

ResolverAnswer ClearingResolver::resolve(const std::vector<std::size_t>& cycle, const WorldView& world) {
  if (auto rotation = rotation_of(cycle, world)) return ResolverAnswer{std::move(rotation), false, ""};

  const Layout& layout = world.layout();
  if (!planner_ || &planner_->layout() != &layout) planner_ = std::make_unique<RoutePlanner>(layout);
  std::vector<std::vector<NodeIndex>> ways;
  for (std::size_t c : cycle) ways.push_back(way_of(world, *planner_, c));
  std::vector<std::size_t> members = cycle;
  std::sort(members.begin(), members.end());
  const auto remembered = remembered_refuges(members, world.now_s());

  const auto plan_for = [&](std::size_t i, bool without_others, double& cost_m) {
    std::vector<char> blocked(layout.node_count(), 0);
    std::vector<char> not_refuge(layout.node_count(), 0);
    for (std::size_t j = 0; j < cycle.size(); ++j) {
      if (j == i) continue;
      blocked[world.agv(cycle[j]).node] = 1;
      for (NodeIndex n : ways[j]) not_refuge[n] = 1;
    }
    if (!without_others) {
      for (NodeIndex n : remembered) not_refuge[n] = 1;
    }
    ClearingSearch search(world, config_, cycle, without_others);
    return search.clear(cycle[i], blocked, not_refuge, config_.max_chain, cost_m, true);
  };

  std::optional<Resolution> best;
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    double cost_m = 0.0;
    auto moves = plan_for(i, false, cost_m);
    if (moves.empty()) continue;
    // Fewest metres, then the lowest priority (highest index) moves.
    const bool better = !best || cost_m < best->cost_m - 1e-9 ||
                        (cost_m <= best->cost_m + 1e-9 && cycle[i] > best->mover());
    if (!better) continue;
    Resolution r;
    r.kind = ResolutionKind::back_off;
    r.moves = std::move(moves);
    r.cost_m = cost_m;
    best = std::move(r);
  }
  if (best) {
    const NodeIndex refuge = best->moves.back().path.back();
    const Node& node = layout.node(refuge);
    best->why = fmt::format("AGV {} backs off to {} {}", best->mover() + 1, to_string(node.kind), node.id);
    if (best->moves.size() > 1) {
      std::vector<std::size_t> pushed;
      for (std::size_t k = 0; k + 1 < best->moves.size(); ++k) pushed.push_back(best->moves[k].agv);
      best->why += fmt::format(" (AGV{} {} clear{} the way)", pushed.size() > 1 ? "s" : "",
                               agv_list(pushed), pushed.size() > 1 ? "" : "s");
    }
    memory_.push_back(Remembered{world.now_s(), members, refuge});
    if (memory_.size() > config_.memory_size) memory_.pop_front();
    return ResolverAnswer{std::move(best), false, ""};
  }
  // Nothing now. Would anything work if the AGVs outside the cycle were gone?
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    double cost_m = 0.0;
    if (!plan_for(i, true, cost_m).empty()) {
      return ResolverAnswer{std::nullopt, false,
                            "none yet: the way out is taken by AGVs that will move on"};
    }
  }
  return ResolverAnswer{std::nullopt, true,
                        fmt::format("none: no AGV of {} can reach a place off the others' ways within {:g} m",
                                    agv_list(cycle), config_.max_clearing_m)};
}

std::unique_ptr<DeadlockResolver> make_default_resolver() {
  return std::make_unique<ClearingResolver>();
}

}  // namespace agvsim
