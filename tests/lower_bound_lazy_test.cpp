// The order bounds from shared reverse searches (one per drop-off set and
// payload, cut short at the last pickup; one pose search per pickup set) and
// computed when the run ends: the same values, bit for bit, as the per-leg
// tables they replace, and the same refusals before the run.
#include "agvsim/core/lower_bound.hpp"
#include "agvsim/core/simulation.hpp"
#include "agvsim/core/turn_aware_lower_bound.hpp"
#include "agvsim/graph/shortest_path.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "support/random_layout.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using testing::random_layout;

// The order bound as it was: one full reverse table per (unload node,
// payload), the cheapest (load, unload) pair per order, summed in order.
double order_bound_by_full_tables(const Layout& layout, const std::vector<Task>& tasks, const MotionConfig& motion,
                                  const EnergyModel& energy) {
  RoutePlanner planner(layout);
  std::map<std::pair<NodeIndex, double>, std::vector<double>> tables;
  const double service_j =
      energy.stationary_j(motion.load_duration_s) + energy.stationary_j(motion.unload_duration_s);
  double total_j = 0.0;
  for (const Task& task : tasks) {
    const double payload = task.payload_kg.value_or(energy.config().default_payload_kg);
    const ArcCosts costs = ArcCosts::from_function(layout, [&](NodeIndex, const Arc& arc) {
      return energy.drive_j(arc.length_m, cruise_speed_mps(motion, arc, false), payload,
                            motion.acceleration_mps2 > 0.0);
    });
    double best = std::numeric_limits<double>::infinity();
    for (const NodeIndex load : task.load_nodes) {
      for (const NodeIndex unload : task.unload_nodes) {
        auto& table = tables[{unload, payload}];
        if (table.empty()) table = planner.costs_to(unload, costs);
        best = std::min(best, table[load]);
      }
    }
    if (!std::isfinite(best)) throw std::invalid_argument("task '" + task.id + "' cannot be carried out");
    total_j += best + service_j;
  }
  return total_j;
}

// Orders over random nodes, some with alias sets of two or three nodes, a
// few payloads repeated so that searches are shared.
std::vector<Task> random_orders(const Layout& layout, std::mt19937& rng, std::size_t count) {
  std::uniform_int_distribution<NodeIndex> any(0, static_cast<NodeIndex>(layout.node_count() - 1));
  std::uniform_int_distribution<int> set_size(1, 3);
  const std::vector<NodeIndex> drops = {any(rng), any(rng), any(rng), any(rng)};
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < count; ++i) {
    Task t;
    t.id = "o" + std::to_string(i);
    t.load_name = "L";
    t.unload_name = "U";
    for (int k = set_size(rng); k > 0; --k) t.load_nodes.push_back(any(rng));
    // Mostly one of a few drop-offs, as a shift's doors; sometimes anywhere.
    for (int k = set_size(rng); k > 0; --k) t.unload_nodes.push_back(rng() % 3 ? drops[rng() % drops.size()] : any(rng));
    if (rng() % 3 == 0) t.payload_kg = 20.0 * static_cast<double>(rng() % 3);
    t.release_s = static_cast<double>(i);
    tasks.push_back(std::move(t));
  }
  return tasks;
}

std::optional<std::string> refusal_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

TEST(LazyLowerBound, TheOrderBoundEqualsTheFullTableOneBitForBitOnRandomLayouts) {
  std::mt19937 rng(2026);
  std::size_t compared = 0, refused = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const Layout layout = random_layout(rng, 5 + trial % 4, 4 + trial % 3, true);
    MotionConfig motion;
    EnergyConfig config;
    config.preset = trial % 2 ? EnergyPreset::physical : EnergyPreset::paper;
    if (trial % 3 == 0) motion.acceleration_mps2 = 0.5;
    const EnergyModel energy(config);
    const std::vector<Task> tasks = random_orders(layout, rng, 40);
    const auto old_refusal = refusal_of([&] { order_bound_by_full_tables(layout, tasks, motion, energy); });
    const auto new_refusal = refusal_of([&] { order_energy_lower_bound_j(layout, tasks, motion, energy); });
    ASSERT_EQ(old_refusal.has_value(), new_refusal.has_value()) << "trial " << trial;
    if (old_refusal) {
      ++refused;
      // The check the engine makes before a run refuses the same task.
      const auto check = refusal_of([&] { check_tasks_reachable(layout, tasks, {}, false); });
      EXPECT_EQ(check, new_refusal) << "trial " << trial;
      continue;
    }
    EXPECT_EQ(order_energy_lower_bound_j(layout, tasks, motion, energy),
              order_bound_by_full_tables(layout, tasks, motion, energy))
        << "trial " << trial;
    EXPECT_EQ(refusal_of([&] { check_tasks_reachable(layout, tasks, {}, false); }), std::nullopt);
    ++compared;
  }
  EXPECT_GT(compared, 5U);
  EXPECT_GT(refused, 0U) << "one-way aisles should leave some order without a route";
}

TEST(LazyLowerBound, TheTurnAwareOrderBoundEqualsOneSearchPerOrder) {
  std::mt19937 rng(17);
  std::size_t compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Layout layout = random_layout(rng, 5, 4, true);
    const MotionConfig motion;
    EnergyConfig config;
    config.preset = trial % 2 ? EnergyPreset::physical : EnergyPreset::paper;
    const EnergyModel energy(config);
    const std::vector<Task> tasks = random_orders(layout, rng, 25);
    double one_by_one_j = 0.0;  // each order alone: its own search, as before
    bool refused = false;
    for (const Task& t : tasks) {
      try {
        one_by_one_j += turn_aware_order_energy_lower_bound_j(layout, {t}, motion, energy);
      } catch (const std::invalid_argument&) {
        refused = true;
      }
    }
    if (refused) {
      EXPECT_THROW(turn_aware_order_energy_lower_bound_j(layout, tasks, motion, energy), std::invalid_argument);
      continue;
    }
    EXPECT_EQ(turn_aware_order_energy_lower_bound_j(layout, tasks, motion, energy), one_by_one_j) << "trial " << trial;
    ++compared;
  }
  EXPECT_GT(compared, 2U);
}

TEST(LazyLowerBound, TheFixedCheckRefusesWhatTheFixedBoundRefuses) {
  std::mt19937 rng(5);
  std::size_t refused = 0, passed = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Layout layout = random_layout(rng, 5, 4);
    std::vector<Task> tasks = random_orders(layout, rng, 6);
    std::uniform_int_distribution<NodeIndex> any(0, static_cast<NodeIndex>(layout.node_count() - 1));
    const std::vector<NodeIndex> homes = {any(rng), any(rng)};
    const MotionConfig motion;
    const EnergyModel energy;
    const auto bound = refusal_of([&] { energy_lower_bound_j(layout, tasks, homes, motion, energy); });
    EXPECT_EQ(refusal_of([&] { check_tasks_reachable(layout, tasks, homes, true); }), bound) << "trial " << trial;
    (bound ? refused : passed) += 1;
  }
  EXPECT_GT(refused, 3U);
  EXPECT_GT(passed, 3U);
}

TEST(LazyLowerBound, ARunsBoundsAreTheOnesComputedBeforeTheRun) {
  const Layout layout = load_layout(std::string(AGVSIM_SOURCE_DIR) + "/data/paper");
  const std::vector<Task> tasks = load_tasks(std::string(AGVSIM_SOURCE_DIR) + "/data/paper/tasks.csv", layout);
  std::vector<Task> orders = tasks;
  for (Task& t : orders) t.agv.reset();
  const SimulationConfig config;
  const EnergyModel energy(config.energy);
  {
    auto policy = make_policy("shortest", layout, 1);
    Simulation sim(layout, tasks, config, *policy);
    const RunResult r = sim.run();
    EXPECT_EQ(r.energy_lower_bound_j, energy_lower_bound_j(layout, tasks, sim.home_nodes(), config.motion, energy));
    EXPECT_EQ(r.energy_lower_bound_tight_j,
              turn_aware_energy_lower_bound_j(layout, tasks, sim.home_nodes(), config.motion, energy));
    EXPECT_EQ(r.energy_lower_bound_j, 515600.0);  // the paper scenario's bound, as always
  }
  SimulationConfig shift = config;
  shift.agv_count = 10;
  auto policy = make_policy("shortest", layout, 1);
  Simulation sim(layout, orders, shift, *policy, nullptr, make_dispatcher("fifo-nearest"));
  const RunResult r = sim.run();
  EXPECT_EQ(r.energy_lower_bound_j, order_energy_lower_bound_j(layout, orders, config.motion, energy));
  EXPECT_EQ(r.energy_lower_bound_j, order_bound_by_full_tables(layout, orders, config.motion, energy));
  EXPECT_EQ(r.energy_lower_bound_tight_j,
            turn_aware_order_energy_lower_bound_j(layout, orders, config.motion, energy));
  // Left out when not asked for.
  shift.tight_lower_bound = false;
  auto again = make_policy("shortest", layout, 1);
  Simulation without(layout, orders, shift, *again, nullptr, make_dispatcher("fifo-nearest"));
  EXPECT_FALSE(without.run().energy_lower_bound_tight_j.has_value());
}

}  // namespace
}  // namespace agvsim
