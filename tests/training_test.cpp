// The episode loop: what each episode reports, stopping early, and that
// training is reproducible from its seed.
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"
#include "agvsim/policies/registry.hpp"
#include "agvsim/policies/training.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

namespace agvsim {
namespace {

const std::string kTiny = std::string(AGVSIM_TEST_DATA_DIR) + "/train/tiny";

struct TinyScenario {
  Layout layout = load_layout(kTiny);
  std::vector<Task> tasks = load_tasks(kTiny + "/tasks.csv", layout);
};

TrainingConfig episodes(std::size_t n, std::uint64_t seed = 1) {
  TrainingConfig c;
  c.episodes = n;
  c.seed = seed;
  c.max_sim_time_s = 2000.0;
  return c;
}

TEST(Train, StopsBeforeTheNextEpisodeWhenAskedTo) {
  const TinyScenario s;
  auto policy = make_learning_policy("qlearning", s.layout, 1);
  std::size_t asked = 0;
  const auto stats = train(s.layout, s.tasks, SimulationConfig{}, *policy, episodes(50), {},
                           [&asked] { return ++asked > 2; });
  ASSERT_EQ(stats.size(), 2U);
  EXPECT_EQ(stats[0].episode, 0U);
  EXPECT_EQ(stats[1].episode, 1U);
}

TEST(Train, EpisodesCountConflictsAndCollisionsAndWallTime) {
  const TinyScenario s;
  auto policy = make_learning_policy("qlearning", s.layout, 1);
  std::size_t progress_calls = 0;
  const auto stats = train(s.layout, s.tasks, SimulationConfig{}, *policy, episodes(30),
                           [&progress_calls](const EpisodeStats&) { ++progress_calls; });
  EXPECT_EQ(progress_calls, 30U);
  std::size_t collisions = 0;
  for (const EpisodeStats& e : stats) {
    // Every conflict is a refused move, and refused moves count as collisions.
    EXPECT_GE(e.collisions, e.conflicts);
    EXPECT_GT(e.wall_s, 0.0);
    collisions += e.collisions;
  }
  // Exploring AGVs drive into walls (invalid moves) on a layout this sparse.
  EXPECT_GT(collisions, 0U);
}

std::string trained_payload(std::uint64_t seed) {
  const TinyScenario s;
  auto policy = make_learning_policy("qlearning", s.layout, seed);
  train(s.layout, s.tasks, SimulationConfig{}, *policy, episodes(40, seed));
  std::ostringstream out;
  policy->save(out);
  return out.str();
}

TEST(Train, IsReproducibleFromItsSeed) {
  EXPECT_EQ(trained_payload(5), trained_payload(5));
  EXPECT_NE(trained_payload(5), trained_payload(6));
}

}  // namespace
}  // namespace agvsim
