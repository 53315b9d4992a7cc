// Flyvbjerg–Petersen blocking (engine/observables/blocking_error.hpp) against series whose variance
// of the mean is known: independent samples, and an AR(1) process x_t = rho x_{t-1} + e_t, for
// which
//   Var(mean of n) = s^2/n [1 + 2 sum_{k=1}^{n-1} (1 - k/n) rho^k],  s^2 = Var(e)/(1 - rho^2),
// -> s^2/n (1 + rho)/(1 - rho) for n >> 1/(1 - rho).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/observables/blocking_error.hpp"

namespace densa {
namespace {

// A stationary AR(1) series of unit innovation variance (x_0 drawn from the stationary law).
std::vector<double> ar1(std::size_t n, double rho, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  x[0] = g(rng) / std::sqrt(1.0 - rho * rho);
  for (std::size_t t = 1; t < n; ++t) x[t] = rho * x[t - 1] + g(rng);
  return x;
}

double ar1_error_of_mean(std::size_t n, double rho) {
  const double s2 = 1.0 / (1.0 - rho * rho);
  double sum = 1.0, rk = 1.0;
  for (std::size_t k = 1; k < n; ++k) {
    rk *= rho;
    sum += 2.0 * (1.0 - static_cast<double>(k) / static_cast<double>(n)) * rk;
  }
  return std::sqrt(s2 / static_cast<double>(n) * sum);
}

double mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

TEST(BlockingError, LevelsOfAHandCheckedSeries) {
  // 8 samples: level 0 is the samples, level 1 the pair means {1, 3, 5, 7}, level 2 {2, 6}.
  const std::vector<double> x{0, 2, 2, 4, 4, 6, 6, 8};
  const auto e = engine::blocking_error(x, 2);
  ASSERT_EQ(e.levels.size(), 3u);
  EXPECT_EQ(e.levels[1].blocks, 4);
  // {1, 3, 5, 7}: sum of squares about 4 = 20; err = sqrt(20 / (4 * 3)).
  EXPECT_NEAR(e.levels[1].err, std::sqrt(20.0 / 12.0), 1e-14);
  EXPECT_NEAR(e.levels[1].err_of_err, std::sqrt(20.0 / 12.0) / std::sqrt(6.0), 1e-14);
  // {2, 6}: err = sqrt(8 / 2) = 2.
  EXPECT_NEAR(e.levels[2].err, 2.0, 1e-14);
  ASSERT_TRUE(e.err_naive);
  EXPECT_NEAR(*e.err_naive, e.levels[0].err, 0.0);
}

TEST(BlockingError, AnOddBlockIsDroppedWhenPairing) {
  const auto e = engine::blocking_error({1, 2, 3, 4, 5, 6, 7}, 2);
  ASSERT_EQ(e.levels.size(), 2u);  // 7 samples -> 3 pairs -> 1 block (no variance)
  EXPECT_EQ(e.levels[1].blocks, 3);
  EXPECT_NEAR(e.levels[1].err, std::sqrt(8.0 / 6.0), 1e-14);  // {1.5, 3.5, 5.5}
}

TEST(BlockingError, IndependentSamplesGiveSigmaOverRootN) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(3.0, 2.0);
  std::vector<double> x(1 << 16);
  for (auto& v : x) v = g(rng);
  const auto e = engine::blocking_error(x, 8);
  ASSERT_TRUE(e.err && e.level);
  EXPECT_TRUE(e.plateau);
  const double truth = 2.0 / std::sqrt(static_cast<double>(x.size()));
  // The estimate's own statistical error at its level: err / sqrt(2 (m - 1)); 4 of them.
  const double tolerance = 4.0 * e.levels[static_cast<std::size_t>(*e.level)].err_of_err;
  EXPECT_NEAR(*e.err, truth, tolerance);
  EXPECT_NEAR(*e.err_naive, truth,
              4.0 * truth / std::sqrt(2.0 * (static_cast<double>(x.size()) - 1.0)));
  // B^3 > 2 n with (err_k / err_0) ~ 1: B = 64, 1024 blocks.
  EXPECT_EQ(e.blocks(), 1024);
}

TEST(BlockingError, CorrelatedSeriesMatchesTheAnalyticVarianceOfTheMean) {
  const double rho = 0.9;  // (1 + rho)/(1 - rho) = 19: the naive error is sqrt(19) too small
  std::mt19937_64 rng(11);
  const auto x = ar1(std::size_t{1} << 20, rho, rng);
  const auto e = engine::blocking_error(x, 8);
  ASSERT_TRUE(e.err && e.level);
  EXPECT_TRUE(e.plateau);
  const double truth = ar1_error_of_mean(x.size(), rho);
  const engine::BlockingLevel& at = e.levels[static_cast<std::size_t>(*e.level)];
  // Statistical error of the estimate (4 of them) plus its bias from blocks of finite length B:
  // relative 2 rho / (B (1 - rho)(1 + rho)) in err^2, i.e. half of that in err.
  const double block = std::pow(2.0, at.level);
  const double bias = truth * rho / (block * (1.0 - rho) * (1.0 + rho));
  EXPECT_NEAR(*e.err, truth, 4.0 * at.err_of_err + bias);
  EXPECT_NEAR(*e.err_naive * std::sqrt((1.0 + rho) / (1.0 - rho)), truth, 0.02 * truth);
  EXPECT_GE(e.blocks(), 256);
}

TEST(BlockingError, ErrorBarsOfCorrelatedSeriesCoverTheTrueMeanTwoTimesInThree) {
  // 400 AR(1) series of 4096 samples, true mean 0: |mean| < err should hold with the
  // probability of a Student t with (blocks - 1) degrees of freedom within +-1 (0.67 for the
  // 16-32 blocks the criterion picks here), a little less from the bias of blocks of 128-256
  // samples (-2 to -4 % in err); binomial sd sqrt(0.67 * 0.33 / 400) = 0.024, tolerance 4 of
  // them. The naive error (samples taken as independent) covers it far less often: the
  // probability of a normal within +-1/sqrt(19), 0.18.
  std::mt19937_64 rng(3);
  int covered = 0, covered_naive = 0, plateaus = 0;
  const int series = 400;
  for (int s = 0; s < series; ++s) {
    const auto x = ar1(4096, 0.9, rng);
    const auto e = engine::blocking_error(x, 8);
    ASSERT_TRUE(e.err);
    const double m = std::abs(mean(x));
    covered += m < *e.err;
    covered_naive += m < *e.err_naive;
    plateaus += e.plateau;
  }
  EXPECT_EQ(plateaus, series);
  EXPECT_NEAR(covered / static_cast<double>(series), 0.67, 4 * 0.024);
  EXPECT_LT(covered_naive / static_cast<double>(series), 0.3);
}

TEST(BlockingError, ASeriesShorterThanItsCorrelationReachesNoPlateau) {
  // rho = 0.99: correlated over ~200 samples; 351 samples (the default steady window of a run to
  // strain 5 at thermo_every = 0.01) cannot resolve it.
  std::mt19937_64 rng(5);
  const auto x = ar1(351, 0.99, rng);
  const auto e = engine::blocking_error(x, 8);
  ASSERT_TRUE(e.err && e.level);
  EXPECT_FALSE(e.plateau);
  EXPECT_GE(e.blocks(), 8);  // the deepest level that still has analysis.blocks blocks
  EXPECT_GT(*e.err, *e.err_naive);
  EXPECT_LT(*e.err, ar1_error_of_mean(351, 0.99));  // a lower bound
}

TEST(BlockingError, FewerSamplesThanMinimumBlocksGiveNoErrorBar) {
  const auto e = engine::blocking_error({1.0, 2.0, 4.0, 3.0, 5.0}, 8);
  EXPECT_FALSE(e.err);
  EXPECT_FALSE(e.level);
  EXPECT_FALSE(e.plateau);
  ASSERT_TRUE(e.err_naive);  // the samples taken as independent
  EXPECT_GT(*e.err_naive, 0.0);
  EXPECT_FALSE(engine::blocking_error({1.0}, 2).err_naive);
  EXPECT_FALSE(engine::blocking_error({}, 2).err_naive);
}

TEST(BlockingError, AConstantSeriesIsKnownExactly) {
  const auto e = engine::blocking_error(std::vector<double>(100, 1.25), 8);
  ASSERT_TRUE(e.err);
  EXPECT_EQ(*e.err, 0.0);
  EXPECT_TRUE(e.plateau);
  EXPECT_EQ(e.level.value_or(-1), 0);
  // Constant but for rounding that changes every 100 rows (a sum of equal terms in an order
  // that changes with the neighbour list): the same, not "no plateau".
  std::vector<double> rounded(851, 1.25);
  for (std::size_t k = 0; k < rounded.size(); ++k)
    if ((k / 100) % 2) rounded[k] = std::nextafter(1.25, 2.0);
  const auto r = engine::blocking_error(rounded, 8);
  EXPECT_TRUE(r.plateau);
  EXPECT_EQ(r.level.value_or(-1), 0);
  EXPECT_LT(r.err.value_or(1.0), 1e-15);
}

}  // namespace
}  // namespace densa
