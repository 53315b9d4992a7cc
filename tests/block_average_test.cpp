#include <gtest/gtest.h>

#include <random>

#include "engine/block_average.hpp"

namespace densa {
namespace {

TEST(BlockAverage, MeanAndErrorOfKnownBlocks) {
  // Four blocks of two samples with block means 1, 2, 3, 4.
  const std::vector<double> x{1, 1, 2, 2, 3, 3, 4, 4};
  const auto e = engine::block_average(x, 4);
  EXPECT_DOUBLE_EQ(e.mean, 2.5);
  // sd of {1,2,3,4} = sqrt(5/3); err = sd / sqrt(4)
  EXPECT_NEAR(e.err, std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
}

TEST(BlockAverage, ErrorOfWhiteNoiseScalesAsOneOverRootN) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(3.0, 2.0);
  std::vector<double> x(80000);
  for (auto& v : x) v = g(rng);
  const auto e = engine::block_average(x, 16);
  EXPECT_NEAR(e.mean, 3.0, 4 * 2.0 / std::sqrt(80000.0));
  EXPECT_NEAR(e.err, 2.0 / std::sqrt(80000.0), 0.5 * 2.0 / std::sqrt(80000.0));
}

}  // namespace
}  // namespace densa
