// The engine's pool of park spots, chargers or repair bays, on its own.
#include "../core/src/spot_pool.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <optional>
#include <vector>

namespace agvsim {
namespace {

constexpr double kNoRoute = std::numeric_limits<double>::infinity();

// Distances from one place to each spot node; a node not listed has no route.
struct Table {
  std::map<NodeIndex, double> metres;
  double operator()(NodeIndex spot) const {
    const auto it = metres.find(spot);
    return it == metres.end() ? kNoRoute : it->second;
  }
};

const auto kAny = [](std::size_t) { return true; };

TEST(SpotPool, KnowsItsSpotsInTheGivenOrder) {
  const SpotPool pool({7, 3, 9});
  EXPECT_EQ(pool.size(), 3U);
  EXPECT_FALSE(pool.empty());
  EXPECT_EQ(pool.spots(), (std::vector<NodeIndex>{7, 3, 9}));
  EXPECT_EQ(pool.index_of(3), 1U);
  EXPECT_TRUE(pool.contains(9));
  EXPECT_FALSE(pool.contains(4));
  EXPECT_TRUE(SpotPool().empty());
}

TEST(SpotPool, ClaimAndReleaseSetTheHolder) {
  SpotPool pool({7, 3, 9});
  EXPECT_EQ(pool.holder(3), std::nullopt);
  pool.claim(3, 5);
  EXPECT_EQ(pool.holder(3), 5U);
  EXPECT_EQ(pool.holder_at(1), 5U);
  EXPECT_EQ(pool.held_count(), 1U);
  EXPECT_TRUE(pool.free_for(1, 5));
  EXPECT_FALSE(pool.free_for(1, 6));
  EXPECT_TRUE(pool.free_for(0, 6));
  pool.claim(3, 6);  // the engine decides; the pool just records the new holder
  EXPECT_EQ(pool.holder(3), 6U);
  pool.release(3);
  EXPECT_EQ(pool.holder(3), std::nullopt);
  EXPECT_EQ(pool.held_count(), 0U);
}

TEST(SpotPool, ANodeThatIsNoSpotHasNoHolder) {
  SpotPool pool({7});
  pool.claim(7, 0);
  EXPECT_EQ(pool.holder(8), std::nullopt);
}

TEST(SpotPool, NearestTakesTheShortestRouteAmongAcceptedSpots) {
  SpotPool pool({7, 3, 9});
  const Table from_here{{{7, 30.0}, {3, 10.0}, {9, 20.0}}};
  EXPECT_EQ(pool.nearest(from_here, kAny), 3U);
  pool.claim(3, 1);
  EXPECT_EQ(pool.nearest(from_here, [&](std::size_t k) { return pool.free_for(k, 2); }), 9U);
  EXPECT_EQ(pool.nearest(from_here, [&](std::size_t k) { return pool.free_for(k, 1); }), 3U);
}

TEST(SpotPool, NearestBreaksTiesBySpotOrder) {
  const SpotPool pool({7, 3, 9});
  EXPECT_EQ(pool.nearest(Table{{{7, 5.0}, {3, 5.0}, {9, 5.0}}}, kAny), 7U);
  EXPECT_EQ(pool.nearest(Table{{{7, 6.0}, {3, 5.0}, {9, 5.0}}}, kAny), 3U);
}

TEST(SpotPool, NearestIsNoneWhenNothingIsAcceptedOrReachable) {
  const SpotPool pool({7, 3});
  EXPECT_EQ(pool.nearest(Table{{{7, 1.0}}}, [](std::size_t) { return false; }), kNoNode);
  EXPECT_EQ(pool.nearest(Table{}, kAny), kNoNode);
  EXPECT_EQ(pool.nearest(Table{{{3, 4.0}}}, kAny), 3U);  // the unreachable one is skipped
  EXPECT_EQ(SpotPool().nearest(Table{}, kAny), kNoNode);
}

TEST(SpotPool, TheQueueIsFirstInFirstOut) {
  SpotPool pool({7});
  EXPECT_EQ(pool.dequeue(), std::nullopt);
  pool.enqueue(4);
  pool.enqueue(2);
  pool.enqueue(4);  // the engine keeps its own record of who still waits
  EXPECT_EQ(pool.queue_length(), 3U);
  EXPECT_EQ(pool.dequeue(), 4U);
  EXPECT_EQ(pool.dequeue(), 2U);
  EXPECT_EQ(pool.queue_length(), 1U);
  EXPECT_EQ(pool.dequeue(), 4U);
  EXPECT_EQ(pool.dequeue(), std::nullopt);
}

}  // namespace
}  // namespace agvsim
