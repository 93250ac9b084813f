// Traps: places where a layout every node of which is reachable still gets
// AGVs stuck. `agvsim layout validate` prints them as warnings.
//
// The yardstick is the "well-formed infrastructure" of Čáp, Vokřínek and
// Kleiner, "Complete decentralized method for on-line multi-robot trajectory
// planning in well-formed infrastructures" (ICAPS 2015): every endpoint (a
// place where an AGV starts, ends or stops to work) can be reached from every
// other one, and an AGV standing at an endpoint blocks nobody else's way
// between two other endpoints. Their planners are complete exactly on such
// layouts; on others a fleet can wedge itself for good however it is routed.
// Each kind below is a concrete way to break that, as met on real maps:
//
// - no_park_or_charger (node): from the node no park spot, or no charger, can
//   be reached along aisle directions, so an AGV that gets there can never go
//   home, or goes flat (reverse reachability from the parks / chargers).
//   Skipped for a kind the layout has none of (a MovingAI grid has neither).
// - dead_end_bay (node): a cul-de-sac of one-lane two-way aisles holding more
//   than one node, with a stopping place (any node but a waypoint) in it. It
//   starts at a dead end (a node with one aisle) and runs back through nodes
//   with exactly two such aisles to its mouth: the first node with another
//   aisle (a junction, or a wide or one-way aisle). An AGV standing anywhere
//   in it shuts it for everyone, and two AGVs meeting in it cannot pass: the
//   one driving in must back out all the way. A single bay off a junction (a
//   cul-de-sac of one node, the paper's halt pockets, doors and park spots) is
//   not a trap: the engine admits an AGV onto the junction only while the
//   bay is empty, so one waiting for it waits a node short of the junction,
//   off the way out (docs/engine.md, "Bays"). Reported at the dead end. A cul-de-sac of waypoints only is not
//   reported: nothing sends an AGV there.
// - narrow_run (aisle): a run of one-lane two-way aisles through nodes with
//   exactly two aisles (both of them such), joining two junctions, longer
//   than LayoutTrapConfig::max_narrow_two_way_run_m. A passing place is a
//   branch (a node with a third aisle, e.g. a halt pocket beside the aisle),
//   and a run ends at one, so a run has none by construction. A halt or park
//   node *on* the run (two aisles) is no passing place: an AGV standing there
//   still fills the only lane. Reported at the run's first aisle (lowest
//   index). Runs ending in a dead end are cul-de-sacs (dead_end_bay).
// - park_or_charger_spur (node): a park spot or charger outside the layout's
//   main circulation (its largest strongly connected part): on a one-way spur
//   in (an AGV drives in and can never get out), a one-way spur out (an AGV
//   leaves and can never come back), or cut off; or, inside it, a park spot
//   or charger that lies on the only way from one of its neighbours to another
//   (a one-way pass-through), so an AGV parked or charging there blocks the
//   traffic through it.
#pragma once

#include "agvsim/graph/layout.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace agvsim {

enum class LayoutTrapKind : std::uint8_t { no_park_or_charger, dead_end_bay, narrow_run, park_or_charger_spur };
inline constexpr int kLayoutTrapKindCount = 4;

// "no-park-or-charger", "dead-end-bay", "narrow-run", "park-or-charger-spur".
std::string_view to_string(LayoutTrapKind kind);

struct LayoutTrap {
  LayoutTrapKind kind = LayoutTrapKind::no_park_or_charger;
  NodeIndex node = kNoNode;     // the node, for every kind but narrow_run
  AisleIndex aisle = kNoAisle;  // the run's first aisle, for narrow_run
  std::string message;          // names the nodes by id; no file or line
};

struct LayoutTrapConfig {
  // 20 m: the paper's rack aisles are two-way and one lane for up to 17.5 m
  // between a main or cross aisle and the next (11.25 m between branches,
  // counting the halt pockets), which its fleet of 30 drives; anything longer
  // is flagged: an AGV holds the only lane for more than 20 s at the paper's
  // 1 m/s, and one of two AGVs meeting head-on has that far to back out.
  double max_narrow_two_way_run_m = 20.0;
};

// Every trap, by kind (in the enum's order), then by node or aisle index.
std::vector<LayoutTrap> find_layout_traps(const Layout& layout, const LayoutTrapConfig& config = {});

}  // namespace agvsim
