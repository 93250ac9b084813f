// The discrete-event engine: AGVs carry out tasks on a layout, a routing
// policy decides each move at a node, the safety layer grants or refuses it,
// deadlocks are found when they form and handed to a resolver.
//
// Orders (tasks) are released over time into a pool; a Dispatcher gives
// them to free AGVs (the default, `fixed`, is the paper's task i -> AGV i).
// AGV i starts at the i-th park spot (by id); with nothing to do it parks
// (IdleRule). Batteries drain by the energy model and are recharged at the
// layout's chargers; rack slots keep stock; breakdowns are optional.
// docs/engine.md and docs/shifts.md record the modelling choices.
#pragma once

#include "agvsim/core/battery.hpp"
#include "agvsim/core/breakdowns.hpp"
#include "agvsim/core/deadlock.hpp"
#include "agvsim/core/dispatch.hpp"
#include "agvsim/core/energy_model.hpp"
#include "agvsim/core/motion.hpp"
#include "agvsim/core/policy.hpp"
#include "agvsim/core/rack_stock.hpp"
#include "agvsim/core/records.hpp"
#include "agvsim/core/task.hpp"
#include "agvsim/core/trace.hpp"
#include "agvsim/core/traffic_zone.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace agvsim {

// Where an AGV with nothing to do goes.
enum class IdleRule : std::uint8_t {
  home,          // its own park spot (AGV i -> the i-th park spot): the paper
  nearest_park,  // the nearest park spot no other AGV stands on or heads for
  stay,          // stays where it is; moved to a free park spot or halt bay when in the way
};
std::string_view to_string(IdleRule rule);
std::optional<IdleRule> parse_idle_rule(std::string_view text);

struct SimulationConfig {
  MotionConfig motion;
  EnergyConfig energy;
  std::uint64_t seed = 1;               // for policies and resolvers that draw
  std::size_t agv_count = 0;            // 0: one AGV per task (the paper)
  // Where each AGV starts and what IdleRule::home returns it to (AGV i ->
  // start_nodes[i]); one distinct node per AGV. Empty: home_nodes_for picks
  // them. Set for grid benchmarks whose agents start at given cells (a
  // MovingAI .scen's start cells, a LoRR agent file), park spots or not.
  std::vector<NodeIndex> start_nodes;
  double max_sim_time_s = 8 * 3600.0;   // a run stops with status sim_time_limit
  double max_wall_time_s = 600.0;       // ... or wall_time_limit
  // Parked AGVs with no more work are switched off: the paper charges energy
  // until an AGV is back at its park spot, not while it waits for the others.
  bool charge_parked_after_last_task = false;
  // RunResult::energy_lower_bound_tight_j is searched for when set. Its walk
  // search costs about as much as a whole paper run, so training episodes,
  // which never read it, leave it out (the evaluations and stored runs keep it).
  bool tight_lower_bound = true;
  // A wait-for cycle no AGV can back out of ends the run (status
  // unresolvable_deadlock) when unset. Set, its AGVs decide again after this
  // long instead: a learner that caused the gridlock may choose otherwise,
  // and its episode goes on producing experience (training uses 10 s).
  std::optional<double> unresolvable_deadlock_retry_s;
  // Progress watchdog: when for this long no AGV reaches the goal of an
  // errand or finishes a service (and none charges or is repaired) while work
  // is pending, the fleet is gridlocked (GridlockRecord). Outside a shift the
  // run ends with status gridlock; in a shift the resolver tries to free the
  // fleet and the run ends only when a second window passes without progress.
  // 0 turns it off. 600 s: ten minutes is longer than any single leg on the
  // shipped and generated layouts, and short against a shift.
  double watchdog_s = 600.0;
  // Deadlock resolution (docs/engine.md, "Deadlocks"). A cycle the resolver
  // cannot break now, though the layout could (an AGV loading or driving in
  // the way out), decides again after this long.
  double deadlock_recheck_s = 2.0;
  // An AGV on a back-off whose next node is still taken waits for it this
  // long at most (counted from the resolution), then decides for itself.
  double back_off_patience_s = 30.0;
  // At its refuge an AGV that backed off stays until the AGVs it made way for
  // have driven past (as many nodes as its back-off was long, plus one), but
  // no longer than this.
  double yield_max_s = 60.0;
  // An AGV bound for a bay (a cul-de-sac of at most this many nodes, e.g. a
  // door, halt or park bay: graph/cul_de_sacs.hpp) may drive onto its mouth
  // only while nobody else is in it or driving in: it waits one node short
  // instead of closing the bay's only exit (the two-AGV swap at a door bay on
  // a one-way main aisle that gridlocked whole fleets of hundreds). Longer
  // cul-de-sacs are left to the resolver, which backs the one driving in out
  // along the cul-de-sac itself; admitting one AGV at a time there would
  // serialise AGVs that drive in one behind the other. 0: the safety
  // layer's rules alone.
  std::size_t cul_de_sac_admission_max_nodes = 1;
  // Work in progress per bay: a dynamic dispatcher is offered an order only
  // while some bay it could load or unload at (a one-node cul-de-sac: a door,
  // a dead-end rack slot) has fewer than this many AGVs bound for it; the
  // rest wait in the order queue, not in the aisles. 2: one in the bay, one
  // on the way. Without it an order rate beyond the doors' capacity sends
  // the whole fleet into queues on the aisles past the doors, and throughput
  // collapses (docs/shifts.md, "Capacity"). Fixed dispatch (the paper: every
  // task given to its AGV up front) ignores it. 0: no limit.
  std::size_t max_agvs_per_bay = 4;
  // Traffic zones the safety layer enforces (openTCS blocks, a layout
  // folder's zones.csv; docs/engine.md, "Safety layer"). Empty: none.
  std::vector<TrafficZone> zones;

  // Shifts.
  IdleRule idle = IdleRule::home;
  BatteryConfig battery;
  BreakdownConfig breakdowns;
  RackStockConfig stock;
  // A shift's length: the run ends here (status shift_end when orders are
  // still open), unless everything is done earlier. Overrides max_sim_time_s.
  std::optional<double> shift_s;
  // Battery levels and charger queues are sampled this often (FleetSample),
  // and observers get on_progress.
  double sample_interval_s = 60.0;
};

class SimulationEngine;

class Simulation {
 public:
  // The layout must outlive the simulation; the policy too. Throws
  // std::invalid_argument when the scenario cannot start (too few park spots,
  // a task fixed to an AGV beyond the fleet, a task without endpoints, a task
  // or a way home no route serves).
  // Without a dispatcher, the paper's fixed one.
  Simulation(const Layout& layout, std::vector<Task> tasks, SimulationConfig config,
             RoutingPolicy& policy, std::unique_ptr<DeadlockResolver> resolver = nullptr,
             std::unique_ptr<Dispatcher> dispatcher = nullptr);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void add_observer(SimulationObserver& observer);
  // The park spots the AGVs start from and return to (AGV i -> home_nodes()[i]).
  const std::vector<NodeIndex>& home_nodes() const;
  // Runs to the end; call once.
  RunResult run();

 private:
  std::unique_ptr<SimulationEngine> engine_;
};

// Park spots in id order, the first `count` of them; throws when there are fewer.
std::vector<NodeIndex> default_home_nodes(const Layout& layout, std::size_t count);
// The homes the engine uses: default_home_nodes, or on a layout without any
// park spot (a MovingAI map) each AGV's first load node; throws when neither works.
std::vector<NodeIndex> home_nodes_for(const Layout& layout, const std::vector<Task>& tasks, std::size_t count);
// The same, unless start_nodes is given: then those, checked (one per AGV,
// distinct, nodes of the layout; std::invalid_argument otherwise).
std::vector<NodeIndex> home_nodes_for(const Layout& layout, const std::vector<Task>& tasks, std::size_t count,
                                      const std::vector<NodeIndex>& start_nodes);
// Number of AGVs a task list needs with fixed dispatch: the highest AGV named
// when every task names one, else one per task (or the highest named, if more).
std::size_t fleet_size_for(const std::vector<Task>& tasks);

}  // namespace agvsim
