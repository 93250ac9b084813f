#include "agvsim/core/assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

namespace agvsim {
namespace {

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;
using Matrix = std::vector<std::vector<double>>;
constexpr double kForbidden = 1e300;

double total_cost(const Matrix& cost, const Pairs& pairs) {
  double total = 0.0;
  for (const auto& [r, c] : pairs) total += cost[r][c];
  return total;
}

// The best (most pairs, then least cost) assignment by trying every
// injection of the shorter side into the longer one; any matching extends to
// such an injection, so dropping its forbidden pairs enumerates them all.
struct BruteForceBest {
  std::size_t pairs = 0;
  double cost = 0.0;
};

BruteForceBest brute_force(const Matrix& cost) {
  const std::size_t rows = cost.size();
  const std::size_t cols = cost.front().size();
  const bool rows_short = rows <= cols;
  std::vector<std::size_t> long_side(rows_short ? cols : rows);
  std::iota(long_side.begin(), long_side.end(), std::size_t{0});
  BruteForceBest best;
  bool first = true;
  do {
    BruteForceBest here;
    for (std::size_t i = 0; i < std::min(rows, cols); ++i) {
      const double c = rows_short ? cost[i][long_side[i]] : cost[long_side[i]][i];
      if (c >= kForbidden) continue;
      ++here.pairs;
      here.cost += c;
    }
    if (first || here.pairs > best.pairs || (here.pairs == best.pairs && here.cost < best.cost)) {
      best = here;
      first = false;
    }
  } while (std::next_permutation(long_side.begin(), long_side.end()));
  return best;
}

// Sorted by row, each row and column at most once, no forbidden pair.
void expect_valid(const Matrix& cost, const Pairs& pairs) {
  std::vector<bool> col_used(cost.empty() ? 0 : cost.front().size(), false);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto [r, c] = pairs[i];
    ASSERT_LT(r, cost.size());
    ASSERT_LT(c, col_used.size());
    if (i > 0) {
      EXPECT_LT(pairs[i - 1].first, r);
    }
    EXPECT_FALSE(col_used[c]) << "column " << c << " used twice";
    col_used[c] = true;
    EXPECT_LT(cost[r][c], kForbidden);
  }
}

TEST(MinCostAssignment, EmptyInputsGiveNoPairs) {
  EXPECT_TRUE(min_cost_assignment({}).empty());
  EXPECT_TRUE(min_cost_assignment({{}, {}}).empty());
}

TEST(MinCostAssignment, FindsTheOptimumWhereRowByRowGreedyFails) {
  // Greedy by row: 0-0 (1), 1-2 (6), 2-1 (7) = 14; the optimum is 12.
  const Matrix cost = {{1, 2, 5}, {2, 8, 6}, {4, 7, 9}};
  const Pairs pairs = min_cost_assignment(cost);
  EXPECT_EQ(pairs, (Pairs{{0, 1}, {1, 2}, {2, 0}}));
  EXPECT_DOUBLE_EQ(total_cost(cost, pairs), 12.0);
}

TEST(MinCostAssignment, MoreRowsThanColumnsLeavesTheCostliestRowsOut) {
  const Matrix cost = {{9, 9}, {1, 5}, {8, 8}, {4, 2}};
  EXPECT_EQ(min_cost_assignment(cost), (Pairs{{1, 0}, {3, 1}}));
}

TEST(MinCostAssignment, MoreColumnsThanRowsLeavesTheCostliestColumnsOut) {
  const Matrix cost = {{7, 3, 9, 1}, {2, 3, 9, 1}};
  EXPECT_EQ(min_cost_assignment(cost), (Pairs{{0, 3}, {1, 0}}));
}

TEST(MinCostAssignment, NeverChoosesAForbiddenPair) {
  const Matrix cost = {{kForbidden, 50}, {1, kForbidden}};
  EXPECT_EQ(min_cost_assignment(cost), (Pairs{{0, 1}, {1, 0}}));
}

TEST(MinCostAssignment, AnythingAtOrAboveTheForbiddenCostIsForbidden) {
  const Matrix cost = {{100, 150}, {99, 250}};
  EXPECT_EQ(min_cost_assignment(cost, 100.0), (Pairs{{1, 0}}));
}

TEST(MinCostAssignment, ARowWithOnlyForbiddenPairsStaysOut) {
  const Matrix cost = {{kForbidden, kForbidden}, {3, 4}};
  EXPECT_EQ(min_cost_assignment(cost), (Pairs{{1, 0}}));
  EXPECT_TRUE(min_cost_assignment({{kForbidden}}).empty());
}

TEST(MinCostAssignment, PrefersMorePairsOverACheaperSmallerAssignment) {
  // Taking the cheap 0-0 alone would leave row 1 without any allowed column.
  const Matrix cost = {{1, 2}, {3, kForbidden}};
  const Pairs pairs = min_cost_assignment(cost);
  EXPECT_EQ(pairs, (Pairs{{0, 1}, {1, 0}}));
  EXPECT_DOUBLE_EQ(total_cost(cost, pairs), 5.0);
}

TEST(MinCostAssignment, HandlesFractionalCostsThatDifferInTheLastDecimals) {
  const Matrix cost = {{0.1, 0.2, 0.3}, {0.2, 0.1 + 0.2, 0.1}, {0.3, 0.1, 0.30000000001}};
  const Pairs pairs = min_cost_assignment(cost);
  EXPECT_EQ(pairs, (Pairs{{0, 0}, {1, 2}, {2, 1}}));
  EXPECT_NEAR(total_cost(cost, pairs), 0.3, 1e-12);
}

TEST(MinCostAssignment, RejectsRaggedAndNegativeCosts) {
  EXPECT_THROW(min_cost_assignment({{1, 2}, {3}}), std::invalid_argument);
  EXPECT_THROW(min_cost_assignment({{1, -2}}), std::invalid_argument);
  EXPECT_THROW(min_cost_assignment({{1, std::nan("")}}), std::invalid_argument);
}

// Fractional costs are where a double min-cost flow goes wrong (Boost's
// Dijkstra sees reduced costs of -1e-16 and throws negative_edge), so most
// matrices here have them, some with repeated values and forbidden pairs.
TEST(MinCostAssignment, AgreesWithBruteForceOnRandomSmallMatrices) {
  std::mt19937_64 rng(20261212);
  std::uniform_int_distribution<std::size_t> size(1, 6);
  std::uniform_real_distribution<double> fractional(0.0, 1000.0);
  std::uniform_int_distribution<int> tenths(0, 20);
  std::uniform_int_distribution<int> kind(0, 9);
  constexpr int kMatrices = 3000;
  for (int m = 0; m < kMatrices; ++m) {
    const std::size_t rows = size(rng);
    const std::size_t cols = size(rng);
    Matrix cost(rows, std::vector<double>(cols));
    for (auto& row : cost) {
      for (double& c : row) {
        const int k = kind(rng);
        c = k == 0 ? kForbidden : k <= 3 ? 0.1 * tenths(rng) : fractional(rng);
      }
    }
    const Pairs pairs = min_cost_assignment(cost);
    expect_valid(cost, pairs);
    const BruteForceBest best = brute_force(cost);
    ASSERT_EQ(pairs.size(), best.pairs) << "matrix " << m;
    ASSERT_NEAR(total_cost(cost, pairs), best.cost, 1e-9 * (1.0 + best.cost)) << "matrix " << m;
  }
}

TEST(MinCostAssignment, AgreesWithBruteForceAtLargeCostMagnitudes) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> energy_j(1e5, 1e9);
  for (int m = 0; m < 300; ++m) {
    Matrix cost(5, std::vector<double>(4));
    for (auto& row : cost) {
      for (double& c : row) c = energy_j(rng);
    }
    const Pairs pairs = min_cost_assignment(cost);
    const BruteForceBest best = brute_force(cost);
    ASSERT_EQ(pairs.size(), 4u);
    ASSERT_NEAR(total_cost(cost, pairs), best.cost, 1e-9 * best.cost) << "matrix " << m;
  }
}

}  // namespace
}  // namespace agvsim
