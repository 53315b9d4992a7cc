// The steady-state mean of one thermo column (engine/observables/steady_average.hpp): every defined
// sample of the window counts, undefined ones (NaN) are left out and counted, no sample is no mean.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/observables/steady_average.hpp"

namespace densa {
namespace {

TEST(SteadyAverage, MeanUsesEverySampleOfTheWindow) {
  // 13 samples and 8 blocks: all 13 enter the mean, not the last 8 x floor(13 / 8).
  std::vector<double> x;
  for (int k = 0; k < 13; ++k) x.push_back(k * k);
  const auto a = engine::steady_average(x, 8);
  ASSERT_TRUE(a.mean);
  EXPECT_DOUBLE_EQ(*a.mean, 650.0 / 13.0);  // sum of k^2 for k < 13 = 650
  EXPECT_EQ(a.samples, 13);
  EXPECT_EQ(a.undefined, 0);
}

TEST(SteadyAverage, UndefinedSamplesAreLeftOutAndCounted) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto a = engine::steady_average({1.0, nan, 3.0, nan, 5.0, 7.0}, 2);
  ASSERT_TRUE(a.mean);
  EXPECT_DOUBLE_EQ(*a.mean, 4.0);
  EXPECT_EQ(a.samples, 4);
  EXPECT_EQ(a.undefined, 2);
  ASSERT_TRUE(a.error.err_naive);
  EXPECT_TRUE(std::isfinite(*a.error.err_naive));
}

TEST(SteadyAverage, NoDefinedSampleIsNoMeanAndNoError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& x : {std::vector<double>{}, std::vector<double>{nan, nan}}) {
    const auto a = engine::steady_average(x, 8);
    EXPECT_FALSE(a.mean);
    EXPECT_FALSE(a.error.err);
    EXPECT_FALSE(a.error.err_naive);
    EXPECT_EQ(a.samples, 0);
  }
}

TEST(SteadyAverage, OneSampleHasAMeanButNoErrorBar) {
  const auto a = engine::steady_average({2.5}, 8);
  ASSERT_TRUE(a.mean);
  EXPECT_EQ(*a.mean, 2.5);
  EXPECT_FALSE(a.error.err);
  EXPECT_FALSE(a.error.err_naive);
}

}  // namespace
}  // namespace densa
