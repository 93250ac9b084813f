// The one interface every routing policy implements (classical planners and
// learners alike). The engine asks for a decision whenever an AGV stands at a
// node with somewhere to go; learners also observe each finished transition.
#pragma once

#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/core/records.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace agvsim {

enum class AgvActivity : std::uint8_t { idle, moving, waiting, halted, servicing, charging, broken, flat };

struct AgvSnapshot {
  NodeIndex node = kNoNode;     // where it stands, or the node it left while moving
  NodeIndex to_node = kNoNode;  // while moving: the node it drives to
  double heading_rad = 0.0;
  AgvActivity activity = AgvActivity::idle;
  TaskPhase phase = TaskPhase::idle;
  NodeIndex goal = kNoNode;
  // While waiting for the safety layer: the node it waits to enter.
  NodeIndex waiting_to = kNoNode;
};

// Read-only facts about the world at decision time.
class WorldView {
 public:
  virtual ~WorldView() = default;
  virtual const Layout& layout() const = 0;
  virtual const MotionConfig& motion() const = 0;
  virtual const EnergyModel& energy() const = 0;
  virtual double now_s() const = 0;
  virtual std::size_t agv_count() const = 0;
  virtual AgvSnapshot agv(std::size_t index) const = 0;
  // The AGV holding a node (standing, arriving or still clearing it), if any.
  virtual std::optional<std::size_t> node_holder(NodeIndex node) const = 0;
  // Would the safety layer grant agv the move from its node to `to` right now?
  virtual bool can_move(std::size_t agv, NodeIndex to) const = 0;
  // Would the aisle to `to` take the move (no opposite traffic on a one-lane
  // aisle), whoever holds the node `to`? What a rotation of a cycle needs.
  virtual bool lane_open(std::size_t agv, NodeIndex to) const { return can_move(agv, to); }
  // Battery state of charge in [0, 1]; 1 where batteries are not modelled.
  virtual double state_of_charge(std::size_t /*agv*/) const { return 1.0; }
};

// An AGV that will not move for long (a flat battery, a breakdown): waiting
// behind it is waiting for good, so planners route around it.
inline bool is_immobile(AgvActivity activity) {
  return activity == AgvActivity::flat || activity == AgvActivity::broken;
}
// The immobile AGV holding `node`, if any.
inline std::optional<std::size_t> immobile_holder(const WorldView& world, NodeIndex node) {
  const auto h = world.node_holder(node);
  if (h && is_immobile(world.agv(*h).activity)) return h;
  return std::nullopt;
}

struct DecisionContext {
  std::size_t agv = 0;
  NodeIndex node = kNoNode;
  double heading_rad = 0.0;
  TaskPhase phase = TaskPhase::idle;
  NodeIndex goal = kNoNode;
  double payload_kg = 0.0;
  // The move the safety layer just refused, so a planner may choose another
  // way; kNoNode on an ordinary decision.
  NodeIndex refused_to = kNoNode;
  const WorldView* world = nullptr;  // non-owning; valid during the call
};

struct Decision {
  Action action = Action::halt;
  // Planners name the next node; the action then follows from the geometry.
  NodeIndex next = kNoNode;
  // With halt: stay until this time (a reservation plan's departure), instead
  // of the motion config's halt duration. Ignored when not later than now.
  std::optional<double> halt_until_s;

  static Decision act(Action a) { return Decision{a, kNoNode, std::nullopt}; }
  static Decision go_to(NodeIndex n) { return Decision{Action::forward, n, std::nullopt}; }
  static Decision halt_until(double t_s) { return Decision{Action::halt, kNoNode, t_s}; }
};

// What one decision led to, reported when the AGV reaches its next decision
// point (or its goal). Learners turn this into a reward.
struct Transition {
  std::size_t agv = 0;
  NodeIndex from = kNoNode;
  NodeIndex to = kNoNode;  // where it stands now
  NodeIndex goal = kNoNode;
  TaskPhase phase = TaskPhase::idle;
  Action action = Action::halt;
  double speed_mps = 0.0;  // signed: negative when driving in reverse
  double turn_rad = 0.0;
  double duration_s = 0.0;
  double energy_j = 0.0;
  double distance_m = 0.0;
  bool refused = false;   // the safety layer refused the move (would have hit an AGV)
  bool invalid = false;   // no edge in that direction (would have hit an obstacle)
  bool reached_goal = false;
  bool episode_done = false;
  // episode_done because the run was cut short (a time limit, a gridlock)
  // while this AGV still had work: not a terminal state, so learners
  // bootstrap from where it stands (Pardo et al., "Time Limits in
  // Reinforcement Learning", ICML 2018).
  bool truncated = false;
};

// A task names several nodes for one end (the paper's six doors): the engine
// asks the policy which one the AGV goes to, when the AGV sets off for it.
struct EndpointChoice {
  std::size_t agv = 0;
  TaskPhase phase = TaskPhase::idle;  // to_load: choosing a load node; loaded: an unload node
  std::span<const NodeIndex> candidates;
  // Where the AGV goes from the chosen node: the task's unload nodes after a
  // load, its home after an unload (the engine's guess: another task may come).
  std::span<const NodeIndex> then_to;
  double payload_kg = 0.0;       // carried on the way to the chosen node
  double then_payload_kg = 0.0;  // carried from it on to then_to
  const WorldView* world = nullptr;  // non-owning; valid during the call
};

class RoutingPolicy {
 public:
  virtual ~RoutingPolicy() = default;
  virtual std::string_view name() const = 0;
  virtual void start_run(const WorldView& /*world*/) {}
  virtual Decision decide(const DecisionContext& context) = 0;
  virtual void observe(const Transition& /*transition*/) {}
  // One of choice.candidates, or nullopt for the engine's own choice (the
  // fewest AGVs bound there, then the nearest in a straight line).
  virtual std::optional<NodeIndex> choose_endpoint(const EndpointChoice& /*choice*/) { return std::nullopt; }
  virtual void end_run(const WorldView& /*world*/) {}
};

}  // namespace agvsim
