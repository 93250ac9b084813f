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
  NodeIndex to = kNoNode;
  std::string why;  // recorded as the deadlock's resolution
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
  bool prefer_halt_bays = true;
};

// The default: the lowest-priority AGV of the cycle that has a free neighbour
// (other than the node it waited for) drives there; a halt bay is preferred,
// then the neighbour farthest from the rest of the cycle.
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
