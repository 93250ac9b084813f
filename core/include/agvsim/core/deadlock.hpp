// Deadlocks: a cycle in the wait-for graph (each AGV waits for a node, or a
// one-lane aisle, the next one holds), the head-on standoff of two AGVs in a
// narrow aisle included. The engine finds the cycle when the last wait closes
// it and hands it to a resolver, which answers what a fleet controller would
// do, or why nothing can be done yet.
//
// The default, ClearingResolver, follows what fleet managers do (openTCS and
// Open-RMF negotiate who yields and where to) on the ideas of
// - Čáp, Vokřínek & Kleiner, "Complete decentralized method for on-line
//   multi-robot trajectory planning in well-formed infrastructures", ICAPS
//   2015: a conflict is solvable when an AGV can stand somewhere off the
//   others' ways (an endpoint that blocks nobody);
// - Okumura et al., "Priority Inheritance with Backtracking for Iterative
//   Multi-agent Path Finding", IJCAI 2019: an AGV in the way of one that
//   must move is pushed in turn (it inherits the need to move), and a push
//   that finds no room backtracks.
// docs/engine.md ("Deadlocks") states the rule and its limits.
#pragma once

#include "agvsim/core/policy.hpp"
#include "agvsim/graph/shortest_path.hpp"

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

// One AGV's part in a resolution: drive through `path`, the last node being
// where it stays until it decides again.
struct ClearingMove {
  std::size_t agv = 0;
  std::vector<NodeIndex> path;
};

enum class ResolutionKind : std::uint8_t {
  rotate,    // every AGV of the cycle moves one node on at once
  back_off,  // one AGV (and the AGVs in its way) drives to a place off the others' ways
};

struct Resolution {
  ResolutionKind kind = ResolutionKind::back_off;
  // back_off: the AGVs in front first (they must clear the way), the cycle's
  // mover last. rotate: one move per cycle member, in cycle order.
  std::vector<ClearingMove> moves;
  // Metres driven by all moves together, plus the penalty of each refuge in an aisle.
  double cost_m = 0.0;
  std::string why;      // recorded as the deadlock's resolution
  std::size_t mover() const { return moves.back().agv; }
};

// The resolver's answer: a resolution, or why there is none.
struct ResolverAnswer {
  std::optional<Resolution> resolution;
  // No resolution, and none exists on this layout whatever the other AGVs do
  // (no member of the cycle could reach a place off the others' ways even
  // with every AGV outside the cycle gone). Otherwise the obstacle is
  // temporary (an AGV driving, loading or charging in the way) and the engine
  // tries again later.
  bool unresolvable = false;
  std::string why;
};

class DeadlockResolver {
 public:
  virtual ~DeadlockResolver() = default;
  virtual std::string_view name() const = 0;
  // cycle[i] waits for a node or aisle held by cycle[i + 1] (and the last for cycle[0]).
  virtual ResolverAnswer resolve(const std::vector<std::size_t>& cycle, const WorldView& world) = 0;
};

struct ClearingResolverConfig {
  // Who backs off: the plan with the fewest metres driven (all AGVs it moves
  // together), ties to the lowest priority (the highest index: task i goes to
  // AGV i, so earlier tasks keep going).
  //
  // A refuge is a free node on nobody's way (off the routes of the cycle's
  // other AGVs to their goals). Halt bays and park spots are where AGVs are
  // meant to stand aside; any other node costs this much extra, so a bay a
  // few metres farther wins over standing in an aisle.
  double aisle_refuge_penalty_m = 5.0;
  // How far the search for a refuge goes, metres driven by the mover. Beyond
  // a few aisles, waiting for the others is cheaper than a long detour.
  double max_clearing_m = 200.0;
  // How many AGVs may be pushed in a chain (each in the way of the previous).
  std::size_t max_chain = 4;
  // A cycle of the same AGVs again within this time: the refuges used for
  // them before are not used again, so a resolution cannot recreate the cycle.
  double memory_s = 300.0;
  // How many past resolutions are remembered.
  std::size_t memory_size = 64;
};

class ClearingResolver final : public DeadlockResolver {
 public:
  explicit ClearingResolver(ClearingResolverConfig config = {}) : config_(config) {}
  std::string_view name() const override { return "clearing"; }
  ResolverAnswer resolve(const std::vector<std::size_t>& cycle, const WorldView& world) override;

 private:
  struct Remembered {
    double time_s = 0.0;
    std::vector<std::size_t> members;  // sorted
    NodeIndex refuge = kNoNode;
  };
  std::vector<NodeIndex> remembered_refuges(const std::vector<std::size_t>& members, double now_s) const;

  ClearingResolverConfig config_;
  std::deque<Remembered> memory_;
  std::unique_ptr<RoutePlanner> planner_;  // the others' ways; built for the first layout seen
};

// The rotation of a cycle, when every member can move one node on at once
// (each waits to enter the node the next one stands on, and no two of them
// would meet head-on in a one-lane aisle); nullopt otherwise.
std::optional<Resolution> rotation_of(const std::vector<std::size_t>& cycle, const WorldView& world);

std::unique_ptr<DeadlockResolver> make_default_resolver();

}  // namespace agvsim
