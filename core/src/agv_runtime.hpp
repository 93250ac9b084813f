// Private to core: what the engine knows about one AGV, in parts by concern,
// so each group of handlers (see simulation_engine.hpp) writes only its own
// part and reads the others' as little as the rules need:
//
//   status   the activity and its accounting spells     every handler, via set_activity
//   motion   where it is, the move, a deadlock back-off  moves
//   wait     the safety layer's refusal it waits on      moves
//   work     the errand, order and goal                  orders, dispatch (battery and
//                                                        breakdowns set their errands)
//   power    battery and charger                         battery (the engine draws energy)
//   faults   a failure and its repair                    breakdowns
//   pending  the transition the policy observes next     moves
#pragma once

#include "agvsim/core/motion.hpp"
#include "agvsim/core/policy.hpp"
#include "agvsim/core/records.hpp"

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

namespace agvsim {

// What the AGV's current goal is for.
enum class Errand : std::uint8_t { none, order, park, charge, repair };

// The activity and the spells the engine charges time and energy to.
struct AgvStatus {
  AgvActivity activity = AgvActivity::idle;
  double since_s = 0.0;  // start of the current stationary spell (energy)
  AgvState state = AgvState::parked;
  double state_since_s = 0.0;
};

struct AgvMotion {
  NodeIndex node = kNoNode;
  double heading_rad = 0.0;
  // The move in progress.
  std::optional<Maneuver> move;
  NodeIndex move_from = kNoNode;
  double move_speed_mps = 0.0;
  double move_since_s = 0.0;         // the move began (its turn, if any, first)
  std::optional<double> departed_s;  // it left the node (after the turn); unset while turning
  // Backing off a deadlock: the nodes still to drive and the record to close
  // when the back-off ends.
  std::deque<NodeIndex> refuge_path;
  std::optional<std::size_t> deadlock;
  double back_off_since_s = 0.0;
  // At the refuge: the AGVs it made way for (with their nodes_driven then),
  // how many nodes each must drive on before it leaves, and until when at most.
  std::vector<std::pair<std::size_t, std::uint64_t>> yield_to;
  std::size_t yield_nodes = 0;
  double yield_until_s = 0.0;
  std::uint64_t nodes_driven = 0;  // arrivals at a node, over the run

  bool backing_off() const { return !refuge_path.empty(); }
};

// Waiting for the safety layer, and the decision event that ends a wait or a halt.
struct AgvWait {
  std::optional<std::size_t> waiting_for;  // blocker AGV
  NodeIndex waiting_to = kNoNode;          // the node it wants to enter
  // The conflict the current wait belongs to: every waiting spell has one,
  // and its duration_s grows with the AGV's wait_s (end_stationary), so
  // that the conflicts' durations add up to the fleet's waiting time.
  std::optional<std::size_t> open_conflict;
  std::optional<std::size_t> last_conflict;  // refused in this decision round
  bool decide_scheduled = false;
};

struct AgvWork {
  TaskPhase phase = TaskPhase::idle;
  Errand errand = Errand::none;
  std::optional<std::size_t> task;
  NodeIndex goal = kNoNode;
  double payload_kg = 0.0;
  NodeIndex park_claim = kNoNode;       // the park spot it holds in the engine's park pool
  double paused_for_dispatch_s = -1.0;  // last instant it stopped to let the dispatcher act
};

struct AgvPower {
  double soc_j = 0.0;
  bool flat = false;  // ran empty: stops at the next node for good
  NodeIndex charger = kNoNode;  // the charger it holds in the engine's charger pool
  std::optional<std::size_t> charge;  // open ChargeRecord
  bool queued_for_charger = false;
};

struct AgvFaults {
  bool failure_pending = false;  // failed while moving or loading: stops at the next chance
  std::optional<std::size_t> breakdown;  // open BreakdownRecord
  bool queued_for_bay = false;  // broken, in the repair bays' queue (at a park spot or where it stands)

  // Failed and not yet repaired: it takes no order and no charger meanwhile.
  bool out_of_service() const { return failure_pending || breakdown.has_value(); }
};

// The transition the policy will observe at the next decision point.
struct PendingTransition {
  std::optional<Transition> transition;
  double energy_start_j = 0.0;
  double start_s = 0.0;
};

struct AgvRuntime {
  AgvStatus status;
  AgvMotion motion;
  AgvWait wait;
  AgvWork work;
  AgvPower power;
  AgvFaults faults;
  PendingTransition pending;
};

}  // namespace agvsim
