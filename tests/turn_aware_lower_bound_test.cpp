// The tight energy lower bound (core/turn_aware_lower_bound.hpp): the
// cheapest walk in the engine's own maneuvers, so it equals an exhaustive
// search on small layouts and the energy of an undisturbed run, is never
// below the present bound and never above a completed run's energy.
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/turn_aware_lower_bound.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "support/scenario_builder.hpp"
#include "support/shipped_scenarios.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace agvsim {
namespace {

using testing::ScenarioBuilder;
using testing::fleet_setting;
using testing::shipped_scenarios;

// Every walk of at most kMaxArcs arcs from the park spot (facing out)
// through load, unload and back, each arc driven as the engine's
// maneuver_to drives it and charged as the engine charges it; the cheapest.
class ExhaustiveWalks {
 public:
  static constexpr int kMaxArcs = 11;

  ExhaustiveWalks(const Layout& layout, const MotionConfig& motion, const EnergyModel& energy)
      : layout_(layout), motion_(motion), energy_(energy) {}

  double cheapest_j(NodeIndex home, NodeIndex load, NodeIndex unload, double payload_kg) {
    goals_ = {load, unload, home};
    payloads_ = {0.0, payload_kg, 0.0};
    best_j_ = std::numeric_limits<double>::infinity();
    walk(home, start_heading_rad(layout_, home), 0, 0.0, 0);
    return best_j_;
  }

 private:
  void walk(NodeIndex at, double heading_rad, std::size_t leg, double cost_j, int arcs) {
    if (cost_j >= best_j_) return;
    if (at == goals_[leg]) {
      if (leg == 2) {
        best_j_ = cost_j;
        return;
      }
      const double service_s = leg == 0 ? motion_.load_duration_s : motion_.unload_duration_s;
      walk(at, heading_rad, leg + 1, cost_j + energy_.stationary_j(service_s), arcs);
    }
    if (arcs == kMaxArcs) return;
    for (const Arc& arc : layout_.arcs_from(at)) {
      const Maneuver m = *maneuver_to(layout_, at, heading_rad, arc.to);
      const double turn_j = energy_.turn_j(m.turn_rad, motion_.max_turn_rate_radps, payloads_[leg]);
      const double drive_j = energy_.drive_j(arc.length_m, cruise_speed_mps(motion_, arc, m.reverse),
                                             payloads_[leg], motion_.acceleration_mps2 > 0.0);
      walk(arc.to, m.new_heading_rad, leg, cost_j + turn_j + drive_j, arcs + 1);
    }
  }

  const Layout& layout_;
  const MotionConfig& motion_;
  const EnergyModel& energy_;
  std::array<NodeIndex, 3> goals_{};
  std::array<double, 3> payloads_{};
  double best_j_ = 0.0;
};

// A 3 x 3 grid with a slanted shortcut and a park spur off one corner.
ScenarioBuilder grid_with_diagonal() {
  ScenarioBuilder s;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) s.node("n" + std::to_string(x) + std::to_string(y), 4.0 * x, 4.0 * y);
  }
  s.park("P", -3.0, 0.0).edge("P", "n00");
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) {
      const std::string n = "n" + std::to_string(x) + std::to_string(y);
      if (x < 2) s.edge(n, "n" + std::to_string(x + 1) + std::to_string(y));
      if (y < 2) s.edge(n, "n" + std::to_string(x) + std::to_string(y + 1));
    }
  }
  s.edge("n00", "n11");
  return s;
}

struct EnergySetting {
  const char* name;
  EnergyConfig energy;
  MotionConfig motion;
};

std::vector<EnergySetting> energy_settings() {
  EnergySetting paper{"paper", {}, {}};
  EnergySetting physical{"physical", {}, {}};
  physical.energy.preset = EnergyPreset::physical;
  EnergySetting accelerating{"physical with acceleration and slow reverse", {}, {}};
  accelerating.energy.preset = EnergyPreset::physical;
  accelerating.motion.acceleration_mps2 = 0.5;
  accelerating.motion.max_reverse_speed_mps = 0.4;
  return {paper, physical, accelerating};
}

TEST(TurnAwareLowerBound, EqualsAnExhaustiveSearchOfTheEnginesManeuversForOneAgvAndOneTask) {
  const ScenarioBuilder s = grid_with_diagonal();
  const NodeIndex home = s.at("P");
  const std::vector<std::pair<std::string, std::string>> legs{
      {"n22", "n02"}, {"n11", "n20"}, {"n12", "n21"}, {"n00", "n22"}, {"n20", "n20"}};
  for (const EnergySetting& setting : energy_settings()) {
    const EnergyModel energy(setting.energy);
    ExhaustiveWalks exhaustive(s.layout, setting.motion, energy);
    for (const auto& [load, unload] : legs) {
      Task task;
      task.id = load + "-" + unload;
      task.load_nodes = {s.at(load)};
      task.unload_nodes = {s.at(unload)};
      task.payload_kg = 80.0;
      const double bound = turn_aware_energy_lower_bound_j(s.layout, {task}, {home}, setting.motion, energy);
      const double optimum = exhaustive.cheapest_j(home, s.at(load), s.at(unload), 80.0);
      EXPECT_NEAR(bound, optimum, 1e-9 * optimum) << setting.name << ", " << task.id;
    }
  }
}

// An L-shaped corridor: every route turns twice each way, which the
// present bound leaves out and the tight bound counts.
TEST(TurnAwareLowerBound, EqualsTheEnergyOfAnUndisturbedRunAndExceedsThePresentBoundByItsTurns) {
  ScenarioBuilder s;
  s.park("P", 0, 0).node("A", 5, 0).node("B", 5, 6).node("C", 11, 6, NodeKind::rack);
  s.edge("P", "A").edge("A", "B").edge("B", "C").task("C", "P");
  s.task("C", "P");  // a second trip starts from the heading the first ended with
  s.tasks[1].agv = 0;
  SimulationConfig config;
  config.agv_count = 1;
  auto policy = make_policy("shortest", s.layout, 1);
  const testing::RunOutput out = testing::run_scenario(s, *policy, config);
  ASSERT_EQ(out.result.status, RunStatus::completed);
  ASSERT_TRUE(out.result.energy_lower_bound_tight_j);
  EXPECT_NEAR(*out.result.energy_lower_bound_tight_j, out.result.total_energy_j, 1e-6);
  // Per trip out: left at A, right at B; back: turn round at C (reverse: none),
  // so the bound's turns are what the engine turned (pi/2 at 1 rad/s, 100 W).
  double turned_rad = 0.0;
  for (const TraceEvent& e : out.trace) {
    if (e.kind == TraceKind::turn) turned_rad += std::abs(e.value);
  }
  EXPECT_GT(turned_rad, 0.0);
  EXPECT_NEAR(*out.result.energy_lower_bound_tight_j - out.result.energy_lower_bound_j,
              EnergyModel().turn_j(turned_rad, config.motion.max_turn_rate_radps, 0.0), 1e-6);
}

TEST(TurnAwareLowerBound, IsAtLeastThePresentBoundAndAtMostTheEnergyOfEveryCompletedRunOfTheScenarioSuite) {
  std::size_t completed = 0;
  for (const std::filesystem::path& folder : shipped_scenarios()) {
    for (const char* policy_name : {"shortest", "dstar-lite", "reserve"}) {
      for (const EnergySetting& setting : energy_settings()) {
        const Layout layout = load_layout(folder.string());
        const std::vector<Task> tasks = load_tasks((folder / "tasks.csv").string(), layout);
        SimulationConfig config;
        config.energy = setting.energy;
        config.motion = setting.motion;
        config.agv_count = fleet_setting(folder);
        auto policy = make_policy(policy_name, layout, 1);
        Simulation sim(layout, tasks, config, *policy);
        const RunResult r = sim.run();
        const std::string what = folder.filename().string() + " / " + policy_name + " / " + setting.name;
        ASSERT_TRUE(r.energy_lower_bound_tight_j) << what;
        // The present bound prices every arc at forward speed. Reversing is
        // never cheaper without acceleration; with it a slow reverse pays
        // less kinetic energy than driving forward, so there the present
        // bound can exceed a real run's energy (no bound) and the tight one
        // (which prices the engine's own reverse) is the lower of the two.
        if (setting.motion.acceleration_mps2 == 0.0) {
          EXPECT_GE(*r.energy_lower_bound_tight_j, r.energy_lower_bound_j * (1 - 1e-12)) << what;
        }
        if (r.status != RunStatus::completed) continue;
        ++completed;
        EXPECT_LE(*r.energy_lower_bound_tight_j, r.total_energy_j * (1 + 1e-12)) << what;
      }
    }
  }
  EXPECT_GE(completed, 3 * 2 * shipped_scenarios().size() / 2);  // most runs finish
}

TEST(TurnAwareLowerBound, TheOrderBoundCountsTheTurnsOfEveryLoadedLegAndNoRunOfDispatchedOrdersBeatsIt) {
  const Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  std::vector<Task> tasks = load_tasks(std::string(AGVSIM_SOURCE_DIR) + "/data/paper/tasks.csv", layout);
  for (Task& t : tasks) t.agv.reset();
  const SimulationConfig config;
  const EnergyModel energy(config.energy);
  const double present = order_energy_lower_bound_j(layout, tasks, config.motion, energy);
  const double tight = turn_aware_order_energy_lower_bound_j(layout, tasks, config.motion, energy);
  EXPECT_GT(tight, present);  // the paper's loaded legs all turn somewhere
  for (const char* dispatcher : {"fifo-nearest", "energy"}) {
    auto policy = make_policy("dstar-lite", layout, 1);
    SimulationConfig shift = config;
    shift.agv_count = 10;
    Simulation sim(layout, tasks, shift, *policy, nullptr, make_dispatcher(dispatcher));
    const RunResult r = sim.run();
    ASSERT_EQ(r.status, RunStatus::completed) << dispatcher;
    EXPECT_EQ(r.energy_lower_bound_tight_j, tight) << dispatcher;
    EXPECT_LE(tight, r.total_energy_j) << dispatcher;
  }
}

}  // namespace
}  // namespace agvsim
