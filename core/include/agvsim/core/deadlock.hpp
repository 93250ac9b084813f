// Deadlocks: a cycle in the wait-for graph (each AGV waits for a node the next
// one holds), including the head-on standoff of two AGVs in a narrow aisle.
// The engine finds the cycle when the last wait closes it; a resolver chooses
// who gets out of the way. Resolvers are pluggable; the default backs the
// lowest-priority AGV of the cycle off to a free neighbour, a halt bay first.
#pragma once

#include "agvsim/core/policy.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

struct BackOff {
  std::size_t agv = 0;
  std::vector<NodeIndex> path;  // the nodes to drive through, the refuge last
  std::string why;              // recorded as the deadlock's resolution
};

class DeadlockResolver {
 public:
  virtual ~DeadlockResolver() = default;
  virtual std::string_view name() const = 0;
  // cycle[i] waits for a node held by cycle[i + 1] (and the last for cycle[0]).
  virtual std::optional<BackOff> resolve(const std::vector<std::size_t>& cycle,
                                         const WorldView& world) = 0;
};

struct BackOffConfig {
  // Priority of AGV i is i: the AGV with the highest index in the cycle backs
  // off first (task i goes to AGV i, so earlier tasks keep going).
  // How far (in nodes) to look for a refuge: a halt bay or a park spot, where
  // the AGV stands off the aisle and the others can pass.
  std::size_t max_refuge_hops = 8;
};

// The default: the lowest-priority AGV of the cycle that can move away (not
// into the node it waited for) drives through free nodes to the nearest
// refuge; with none in reach it backs off one node, to the free neighbour
// farthest from the rest of the cycle, and the next deadlock pushes it on.
class BackOffResolver final : public DeadlockResolver {
 public:
  explicit BackOffResolver(BackOffConfig config = {}) : config_(config) {}
  std::string_view name() const override { return "back-off"; }
  std::optional<BackOff> resolve(const std::vector<std::size_t>& cycle,
                                 const WorldView& world) override;

 private:
  BackOffConfig config_;
};

std::unique_ptr<DeadlockResolver> make_default_resolver();

}  // namespace agvsim
