// Mean, sample standard deviation and Student-t 95% intervals, against values
// computed by hand.
#include "agvsim/reports/summary_stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace agvsim {
namespace {

TEST(StudentT975, MatchesTheTableForSmallSamples) {
  EXPECT_DOUBLE_EQ(student_t_975(1), 12.706);
  EXPECT_DOUBLE_EQ(student_t_975(2), 4.303);
  EXPECT_DOUBLE_EQ(student_t_975(9), 2.262);
  EXPECT_DOUBLE_EQ(student_t_975(30), 2.042);
}

TEST(StudentT975, ExpansionAboveTheTableIsCloseToPublishedValuesAndTendsToTheNormal) {
  EXPECT_NEAR(student_t_975(40), 2.021, 5e-4);
  EXPECT_NEAR(student_t_975(60), 2.000, 5e-4);
  EXPECT_NEAR(student_t_975(120), 1.980, 5e-4);
  EXPECT_NEAR(student_t_975(1'000'000), 1.95996, 1e-4);
  EXPECT_LT(student_t_975(31), student_t_975(30));
}

TEST(Summarize, ThreeValuesGiveMeanSampleStdAndTInterval) {
  // 2, 4, 6: mean 4, squares 4 + 0 + 4 = 8, s = sqrt(8 / 2) = 2,
  // half-width = 4.303 * 2 / sqrt(3) = 4.968677...
  const SampleSummary s = summarize({2.0, 4.0, 6.0});
  EXPECT_EQ(s.n, 3U);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.std_dev, 2.0);
  EXPECT_NEAR(s.ci95_half_width, 4.303 * 2.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(s.ci95_half_width, 4.96868, 1e-5);
}

TEST(Summarize, TwoValuesUseOneDegreeOfFreedom) {
  // 10, 12: mean 11, s = sqrt(2), half-width = 12.706 * sqrt(2) / sqrt(2) = 12.706.
  const SampleSummary s = summarize({10.0, 12.0});
  EXPECT_DOUBLE_EQ(s.mean, 11.0);
  EXPECT_DOUBLE_EQ(s.std_dev, std::sqrt(2.0));
  EXPECT_NEAR(s.ci95_half_width, 12.706, 1e-12);
}

TEST(Summarize, IdenticalValuesHaveZeroWidth) {
  const SampleSummary s = summarize({7.5, 7.5, 7.5, 7.5});
  EXPECT_DOUBLE_EQ(s.mean, 7.5);
  EXPECT_DOUBLE_EQ(s.std_dev, 0.0);
  EXPECT_DOUBLE_EQ(s.ci95_half_width, 0.0);
}

TEST(Summarize, OneValueHasAMeanButNoSpread) {
  const SampleSummary s = summarize({3.0});
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_TRUE(std::isnan(s.std_dev));
  EXPECT_TRUE(std::isnan(s.ci95_half_width));
}

TEST(Summarize, NoValuesGiveNaN) {
  const SampleSummary s = summarize({});
  EXPECT_EQ(s.n, 0U);
  EXPECT_TRUE(std::isnan(s.mean));
}

}  // namespace
}  // namespace agvsim
