// Route-level actions for the learners (docs/learning.md, "Route-level
// actions"): at each decision an AGV chooses among following one of up to
// three distinct cheapest routes to its goal (distinct first arcs, ranked by
// the turn-aware cost to go of turn_aware_cost_to_go.hpp), queueing behind
// whoever blocks route 1, waiting a short or a longer time, or stepping aside
// to a free neighbour where others can pass.
//
// Every option the safety layer would refuse, or that does not exist here, is
// masked (S. Huang, S. Ontañón, "A Closer Look at Invalid Action Masking in
// Policy Gradient Algorithms", FLAIRS 2022): a learner never picks it, never
// takes a max over it and never puts probability on it. The one deliberate
// refusal is `queue`: it drives at route 1's blocked node so that the engine
// queues the AGV there (a counted conflict, visible to the deadlock detector
// and its resolver), which is what `shortest` does when blocked. So a policy
// that always takes the first valid action is `shortest`, and each option's
// prior cost (extra metres against the best free route) gives the learners a
// planner prior to improve on (route_prior_m).
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/graph/turn_aware_cost_to_go.hpp"

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace agvsim {

// The order is the tie-break order of every learner: route 1, else queue
// behind its blocker, gives `shortest`'s behaviour.
enum class RouteAction : std::uint8_t { route_1, queue, wait_short, route_2, route_3, wait_long, step_aside };
inline constexpr int kRouteActionCount = 7;
std::string_view to_string(RouteAction action);

struct RouteActionConfig {
  // The same turn penalty as `shortest` (ShortestPolicyConfig), so route 1 is its route.
  TurnPenalty turn_penalty{0.0, 1.0};
  double wait_short_s = 1.0;
  double wait_long_s = 5.0;
  // After waiting this long at one node the timed waits are masked: the AGV
  // queues (where the deadlock resolver sees it) or moves, so no policy can
  // stand still for ever without the engine knowing.
  double max_timed_wait_s = 30.0;
  // Nodes ahead on each route whose occupancy the AGV observes.
  std::size_t lookahead_nodes = 3;
  // Prior cost of queueing and of the waits, in metres-equivalent beyond route 1
  // (route_prior_m); queue < short wait keeps the untrained choice `shortest`'s.
  double queue_prior_m = 0.5;
  // Where route 1 is free and nobody stands on its next nodes, its first
  // arc is the cheapest way on (the planner is optimal in free space), so the
  // learners drive on without a decision of their own: a learnt decision
  // then spans the stretch to the next place where the way is contested
  // (an option in the semi-MDP sense: Sutton, Precup & Singh 1999). false:
  // the learners decide at every node (ablation).
  bool decide_only_when_contested = true;
};

struct RouteOption {
  bool valid = false;
  NodeIndex next = kNoNode;           // first node driven to (the blocked node for queue)
  double cost_m = kUnreachable;       // turn-aware cost to the goal by this option
  double extra_m = 0.0;               // cost_m minus route 1's cost (>= 0 for routes)
  int occupied_ahead = 0;             // other AGVs on its next lookahead_nodes nodes
  bool oncoming = false;              // one of them drives towards this AGV on a one-lane aisle
};

struct RouteChoice {
  std::array<RouteOption, kRouteActionCount> options{};
  double waited_s = 0.0;              // time already spent at this node
  double best_cost_m = kUnreachable;  // route 1's cost to the goal
  int goal_queue = 0;                 // other AGVs holding or heading for the same goal
  bool valid(RouteAction a) const { return options[static_cast<std::size_t>(a)].valid; }
  // Route 1 is free, nobody is on its next nodes and its cheapest: nothing to decide.
  bool way_clear() const {
    const RouteOption& r = options[0];
    return r.valid && r.occupied_ahead == 0 && !r.oncoming;
  }
  const RouteOption& option(RouteAction a) const { return options[static_cast<std::size_t>(a)]; }
};

// The prior cost of each option in metres-equivalent (route k: its extra
// metres; queue: queue_prior_m; waits: their seconds at 1 m/s; step aside:
// the detour), the planner's opinion the learners start from.
std::array<double, kRouteActionCount> route_prior_m(const RouteChoice& choice,
                                                     const RouteActionConfig& config);

// The decision context of an AGV where it stands now (not at a decision of
// its own: a run cut short), for the value of the state it is in.
DecisionContext context_where_it_stands(const WorldView& world, std::size_t agv, double payload_kg);

// The first valid action in RouteAction order (route 1, else queue, ...): `shortest`.
RouteAction first_valid(const RouteChoice& choice);

class RouteActionSpace {
 public:
  RouteActionSpace(const Layout& layout, RouteActionConfig config = {});

  // Forgets every AGV's waiting clock (a new run).
  void start_run(std::size_t agvs);
  // The options at this decision. Also advances the AGV's waiting clock: the
  // time at one node counts from the first decision taken there.
  RouteChoice choose_from(const DecisionContext& ctx);
  // What the engine is told for an action; an invalid one (only chosen
  // without masking) is driven at regardless, as the engine would see it.
  Decision decision(const RouteChoice& choice, RouteAction action, const DecisionContext& ctx) const;

  const RouteActionConfig& config() const { return config_; }
  TurnAwareCostToGo& cost_to_go() { return cost_to_go_; }

 private:
  struct WaitClock {
    NodeIndex node = kNoNode;
    double since_s = 0.0;
  };
  // Follows the cheapest arcs from `first` for lookahead_nodes nodes.
  void look_ahead(const DecisionContext& ctx, RouteOption& option);

  const Layout* layout_;  // not owned
  RouteActionConfig config_;
  TurnAwareCostToGo cost_to_go_;
  std::vector<WaitClock> clocks_;
};

}  // namespace agvsim
