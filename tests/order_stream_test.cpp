// The order stream: a shift's orders as a non-homogeneous Poisson process on
// the paper's warehouse, reproducible from its seed, with the endpoints each
// type needs and the arrivals shaped by the profile.
#include "agvsim/core/order_stream.hpp"
#include "agvsim/io/layout_io.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>
#include <stdexcept>

namespace agvsim {
namespace {

const std::string kPaper = std::string(AGVSIM_SOURCE_DIR) + "/data/paper";

class OrderStream : public ::testing::Test {
 protected:
  std::vector<Task> orders(const OrderStreamConfig& config) const {
    return generate_orders(paper_, config);
  }
  NodeKind kind(NodeIndex n) const { return paper_.node(n).kind; }

  Layout paper_ = load_layout_folder(kPaper);
};

OrderStreamConfig shift(double hours, double rate_per_hour, std::uint64_t seed = 1) {
  OrderStreamConfig config;
  config.hours = hours;
  config.rate_per_hour = rate_per_hour;
  config.seed = seed;
  return config;
}

bool same_orders(const std::vector<Task>& a, const std::vector<Task>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].type != b[i].type || a[i].load_nodes != b[i].load_nodes ||
        a[i].unload_nodes != b[i].unload_nodes || a[i].release_s != b[i].release_s ||
        a[i].due_s != b[i].due_s) {
      return false;
    }
  }
  return true;
}

// Orders released in [from, to) of the shift, as fractions of its length.
std::size_t released_between(const std::vector<Task>& orders, double shift_s, double from, double to) {
  std::size_t count = 0;
  for (const auto& o : orders) count += o.release_s >= from * shift_s && o.release_s < to * shift_s;
  return count;
}

TEST_F(OrderStream, IsReproducibleFromItsSeed) {
  const auto first = orders(shift(8.0, 125.0, 7));
  EXPECT_FALSE(first.empty());
  EXPECT_TRUE(same_orders(first, orders(shift(8.0, 125.0, 7))));
}

TEST_F(OrderStream, ADifferentSeedGivesDifferentOrders) {
  EXPECT_FALSE(same_orders(orders(shift(8.0, 125.0, 1)), orders(shift(8.0, 125.0, 2))));
}

TEST_F(OrderStream, CountStaysWithinFiveSigmaOfRateTimesHoursForEveryProfile) {
  const double expected = 125.0 * 8.0;  // Poisson: the variance equals the mean
  for (const auto profile : {ArrivalProfile::flat, ArrivalProfile::waves, ArrivalProfile::peak}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      auto config = shift(8.0, 125.0, seed);
      config.profile = profile;
      const double count = static_cast<double>(orders(config).size());
      EXPECT_LE(std::abs(count - expected), 5.0 * std::sqrt(expected))
          << to_string(profile) << " seed " << seed << ": " << count << " orders";
    }
  }
}

TEST_F(OrderStream, EachTypeGoesBetweenTheNodeKindsItNeeds) {
  const auto list = orders(shift(8.0, 125.0));
  std::set<TaskType> seen;
  for (const auto& o : list) {
    seen.insert(o.type);
    ASSERT_EQ(o.load_nodes.size(), 1u) << o.id;
    ASSERT_EQ(o.unload_nodes.size(), 1u) << o.id;
    const NodeIndex load = o.load_nodes.front();
    const NodeIndex unload = o.unload_nodes.front();
    EXPECT_EQ(o.load_name, paper_.node(load).id) << o.id;
    EXPECT_EQ(o.unload_name, paper_.node(unload).id) << o.id;
    switch (o.type) {
      case TaskType::delivered:
        EXPECT_EQ(kind(load), NodeKind::door) << o.id;
        EXPECT_EQ(kind(unload), NodeKind::rack) << o.id;
        break;
      case TaskType::transported:
        EXPECT_EQ(kind(load), NodeKind::rack) << o.id;
        EXPECT_EQ(kind(unload), NodeKind::door) << o.id;
        break;
      case TaskType::relocated:
        EXPECT_EQ(kind(load), NodeKind::rack) << o.id;
        EXPECT_EQ(kind(unload), NodeKind::rack) << o.id;
        EXPECT_NE(load, unload) << o.id;
        break;
    }
  }
  EXPECT_EQ(seen.size(), 3u);
}

TEST_F(OrderStream, DrawsFromEveryDoorAndEveryRack) {
  std::set<NodeIndex> used;
  for (const auto& o : orders(shift(10.0, 2000.0))) {
    used.insert(o.load_nodes.front());
    used.insert(o.unload_nodes.front());
  }
  for (const auto kind : {NodeKind::door, NodeKind::rack}) {
    for (NodeIndex n : paper_.nodes_of_kind(kind)) EXPECT_TRUE(used.contains(n)) << paper_.node(n).id;
  }
}

TEST_F(OrderStream, ReleasesAreSortedWithinTheShiftAndIdsCountUp) {
  const auto list = orders(shift(2.0, 300.0));
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(list.front().id, "O00001");
  for (std::size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list[i].id, fmt::format("O{:05}", i + 1));
    EXPECT_GE(list[i].release_s, 0.0);
    EXPECT_LT(list[i].release_s, 2.0 * 3600.0);
    if (i > 0) {
      EXPECT_LE(list[i - 1].release_s, list[i].release_s) << list[i].id;
    }
  }
}

TEST_F(OrderStream, EachOrderIsDueItsDueAfterTimeAfterRelease) {
  auto config = shift(1.0, 100.0);
  config.due_after_s = 900.0;
  for (const auto& o : orders(config)) {
    ASSERT_TRUE(o.due_s.has_value()) << o.id;
    EXPECT_DOUBLE_EQ(*o.due_s, o.release_s + 900.0) << o.id;
  }
  config.due_after_s.reset();
  for (const auto& o : orders(config)) EXPECT_FALSE(o.due_s.has_value()) << o.id;
}

TEST_F(OrderStream, RespectsTheMixOverALargeSample) {
  const auto list = orders(shift(10.0, 2000.0));  // about 20,000 orders
  std::array<double, 3> share{};
  for (const auto& o : list) share[static_cast<std::size_t>(o.type)] += 1.0;
  for (auto& s : share) s /= static_cast<double>(list.size());
  // 12:12:6; a binomial share of 20,000 has a standard deviation below 0.004.
  EXPECT_NEAR(share[0], 0.4, 0.02);
  EXPECT_NEAR(share[1], 0.4, 0.02);
  EXPECT_NEAR(share[2], 0.2, 0.02);
}

TEST_F(OrderStream, ATypeOfWeightZeroNeverAppears) {
  auto config = shift(8.0, 125.0);
  config.mix = {1.0, 0.0, 3.0};
  const auto list = orders(config);
  EXPECT_FALSE(list.empty());
  for (const auto& o : list) EXPECT_NE(o.type, TaskType::transported) << o.id;
}

TEST_F(OrderStream, FlatSpreadsArrivalsEvenlyOverTheShift) {
  const auto list = orders(shift(10.0, 2000.0));
  const double shift_s = 10.0 * 3600.0;
  const auto n = static_cast<double>(list.size());
  for (const double from : {0.0, 1.0 / 3.0, 2.0 / 3.0}) {
    EXPECT_NEAR(static_cast<double>(released_between(list, shift_s, from, from + 1.0 / 3.0)) / n,
                1.0 / 3.0, 0.02);
  }
}

TEST_F(OrderStream, PeakPutsClearlyMoreArrivalsInTheMiddleThird) {
  auto config = shift(10.0, 2000.0);
  config.profile = ArrivalProfile::peak;
  const auto list = orders(config);
  const double shift_s = 10.0 * 3600.0;
  const auto first = released_between(list, shift_s, 0.0, 1.0 / 3.0);
  const auto middle = released_between(list, shift_s, 1.0 / 3.0, 2.0 / 3.0);
  const auto last = released_between(list, shift_s, 2.0 / 3.0, 1.0);
  // With the default amplitude 0.8 the middle third expects 55 % of the
  // orders and each outer third 22 %.
  EXPECT_GT(middle, 2 * first);
  EXPECT_GT(middle, 2 * last);
}

TEST_F(OrderStream, WavesBunchArrivalsAroundThreeCrests) {
  auto config = shift(10.0, 2000.0);
  config.profile = ArrivalProfile::waves;
  const auto list = orders(config);
  const double shift_s = 10.0 * 3600.0;
  // Crests at 1/6, 1/2, 5/6 of the shift, troughs at 0, 1/3, 2/3 and the end;
  // the windows of width 1/6 around the crests expect 75 % of the orders.
  std::size_t near_crests = 0;
  std::size_t near_troughs = 0;
  for (int wave = 0; wave < 3; ++wave) {
    const double start = wave / 3.0;
    near_troughs += released_between(list, shift_s, start, start + 1.0 / 12.0);
    near_crests += released_between(list, shift_s, start + 1.0 / 12.0, start + 3.0 / 12.0);
    near_troughs += released_between(list, shift_s, start + 3.0 / 12.0, start + 4.0 / 12.0);
    // Each crest window alone also beats the trough windows next to it.
    EXPECT_GT(released_between(list, shift_s, start + 1.0 / 12.0, start + 3.0 / 12.0),
              released_between(list, shift_s, start, start + 1.0 / 12.0) +
                  released_between(list, shift_s, start + 3.0 / 12.0, start + 4.0 / 12.0))
        << "wave " << wave + 1;
  }
  EXPECT_GT(near_crests, 2 * near_troughs);
}

TEST(ArrivalRate, EveryProfileAveragesToTheNominalRate) {
  constexpr int kSteps = 12'000;
  for (const auto profile : {ArrivalProfile::flat, ArrivalProfile::waves, ArrivalProfile::peak}) {
    for (const double amplitude : {0.0, 0.3, 0.8, 1.0}) {
      double sum = 0.0;
      for (int i = 0; i < kSteps; ++i) {
        const double factor = arrival_rate_factor(profile, amplitude, (i + 0.5) / kSteps);
        EXPECT_GE(factor, 0.0);
        EXPECT_LE(factor, 1.0 + amplitude + 1e-12);
        sum += factor;
      }
      EXPECT_NEAR(sum / kSteps, 1.0, 1e-9) << to_string(profile) << " a=" << amplitude;
    }
  }
}

TEST(ArrivalRate, PeakIsHighestInTheMiddleAndWavesAtTheSixths) {
  EXPECT_DOUBLE_EQ(arrival_rate_factor(ArrivalProfile::peak, 0.8, 0.5), 1.8);
  EXPECT_NEAR(arrival_rate_factor(ArrivalProfile::peak, 0.8, 0.0), 0.2, 1e-12);
  for (const double crest : {1.0 / 6.0, 0.5, 5.0 / 6.0}) {
    EXPECT_NEAR(arrival_rate_factor(ArrivalProfile::waves, 0.8, crest), 1.8, 1e-12) << crest;
  }
  EXPECT_NEAR(arrival_rate_factor(ArrivalProfile::waves, 0.8, 1.0 / 3.0), 0.2, 1e-12);
}

TEST(ArrivalProfileNames, RoundTripAndRefuseUnknownNames) {
  for (const auto profile : {ArrivalProfile::flat, ArrivalProfile::waves, ArrivalProfile::peak}) {
    EXPECT_EQ(parse_arrival_profile(to_string(profile)), profile);
  }
  EXPECT_FALSE(parse_arrival_profile("Flat").has_value());
  EXPECT_FALSE(parse_arrival_profile("").has_value());
}

// One door D and one rack R joined by an aisle.
Layout door_and_one_rack() {
  Layout layout;
  layout.add_node({"D", NodeKind::door, {0, 0}, {}});
  layout.add_node({"R", NodeKind::rack, {1, 0}, {}});
  layout.add_aisle({0, 1, 1.0, AisleDirection::both, kNoSpeedLimit, 1});
  return layout;
}

TEST_F(OrderStream, RefusesOutOfRangeParameters) {
  EXPECT_THROW(orders(shift(0.0, 125.0)), std::invalid_argument);
  EXPECT_THROW(orders(shift(-1.0, 125.0)), std::invalid_argument);
  EXPECT_THROW(orders(shift(std::nan(""), 125.0)), std::invalid_argument);
  EXPECT_THROW(orders(shift(8.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(orders(shift(8.0, -5.0)), std::invalid_argument);
  auto config = shift(8.0, 125.0);
  config.mix = {1.0, -1.0, 1.0};
  EXPECT_THROW(orders(config), std::invalid_argument);
  config.mix = {0.0, 0.0, 0.0};
  EXPECT_THROW(orders(config), std::invalid_argument);
  config = shift(8.0, 125.0);
  config.profile_amplitude = 1.5;
  EXPECT_THROW(orders(config), std::invalid_argument);
  config = shift(8.0, 125.0);
  config.due_after_s = -1.0;
  EXPECT_THROW(orders(config), std::invalid_argument);
}

TEST(OrderStreamNodes, RefusesATypeTheLayoutHasNoNodesFor) {
  OrderStreamConfig config;
  const Layout one_rack = door_and_one_rack();
  // Relocations need two racks.
  EXPECT_THROW(generate_orders(one_rack, config), std::invalid_argument);
  config.mix = {1.0, 1.0, 0.0};
  EXPECT_FALSE(generate_orders(one_rack, config).empty());

  Layout racks_only;
  racks_only.add_node({"R1", NodeKind::rack, {0, 0}, {}});
  racks_only.add_node({"R2", NodeKind::rack, {1, 0}, {}});
  racks_only.add_aisle({0, 1, 1.0, AisleDirection::both, kNoSpeedLimit, 1});
  config.mix = {0.0, 1.0, 0.0};  // transported orders need a door
  EXPECT_THROW(generate_orders(racks_only, config), std::invalid_argument);
  config.mix = {0.0, 0.0, 1.0};
  const auto relocations = generate_orders(racks_only, config);
  ASSERT_FALSE(relocations.empty());
  for (const auto& o : relocations) EXPECT_NE(o.load_nodes, o.unload_nodes) << o.id;

  Layout doors_only;
  doors_only.add_node({"D1", NodeKind::door, {0, 0}, {}});
  config.mix = {1.0, 0.0, 0.0};  // delivered orders need a rack
  EXPECT_THROW(generate_orders(doors_only, config), std::invalid_argument);
}

}  // namespace
}  // namespace agvsim
