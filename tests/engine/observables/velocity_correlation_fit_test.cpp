// The least-squares fit of xi, ln c(r) = ln A - r/xi, on binned c(r) with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/observables/velocity_correlation.hpp"

namespace densa {
namespace {

// Sets c(r) of every bin to amplitude exp(-(r - r0)/xi) exp(noise(b)).
template <class Noise>
void fill(engine::VelocityCorrelation& corr, double amplitude, double r0, double xi, Noise noise) {
  for (int b = 0; b < corr.bins(); ++b) {
    corr.sums()[b] = amplitude * std::exp(-(corr.bin_centre(b) - r0) / xi + noise(b));
    corr.counts()[b] = 1.0;
  }
}

// Residuals e_b = delta (+1, -1, -1, +1) repeated over equally spaced bins sum to zero and are
// orthogonal to r (per group of four: k - (k+1) - (k+2) + (k+3) = 0), so the least-squares line
// through ln c is the unperturbed one: xi exactly, although no bin lies on it. A fit through
// two of the bins, or one weighting the bins unevenly, misses xi by ~delta.
TEST(VelocityCorrelationFit, ResidualsOrthogonalToTheLineLeaveTheLeastSquaresLength) {
  engine::VelocityCorrelation corr(8.0, 32);  // bins of width 0.25
  const double delta = 0.05;
  fill(corr, 2.0, 0.0, 1.3, [&](int b) { return (b % 4 == 0 || b % 4 == 3) ? delta : -delta; });
  // All 32 bins fit: c falls to exp(-8/1.3) ~ 2e-3 of its first value, above floor 1e-3.
  const auto xi = corr.fit_length(0.0, 1e-3);
  ASSERT_TRUE(xi);
  EXPECT_NEAR(*xi, 1.3, 1e-12);
}

// Bins far from r = 0 (r in [1000, 1008)): there the normal equations' determinant
// m sum r^2 - (sum r)^2 is 5e-6 of its terms, and their closed form misses xi by 2e-11;
// the QR of [1 r] keeps it to round-off.
TEST(VelocityCorrelationFit, BinsFarFromTheOriginKeepTheLengthToRoundOff) {
  engine::VelocityCorrelation corr(1008.0, 20160);  // bins of width 0.05
  fill(corr, 5.0, 1000.0, 1.7, [](int) { return 0.0; });
  const auto xi = corr.fit_length(1000.0, 0.01);  // c falls below 1 % at r - 1000 = 1.7 ln 100
  ASSERT_TRUE(xi);
  EXPECT_NEAR(*xi, 1.7, 1e-12);
}

TEST(VelocityCorrelationFit, FitStopsAtTheFirstBinBelowTheFloor) {
  // c = exp(-(r - r_0)/2), 1 in the first bin (centre r_0 = 0.125), falls below floor 0.1 at
  // r - r_0 = 2 ln 10 = 4.61, in bin 19; behind it c rises again to 0.5, which would flatten
  // the fit were those bins included.
  engine::VelocityCorrelation corr(10.0, 40);  // bins of width 0.25
  fill(corr, 1.0, corr.bin_centre(0), 2.0, [](int) { return 0.0; });
  ASSERT_LT(corr.value(19), 0.1);
  ASSERT_GT(corr.value(18), 0.1);
  for (int b = 20; b < corr.bins(); ++b) corr.sums()[b] = 0.5;
  EXPECT_NEAR(corr.fit_length(0.0, 0.1).value_or(0.0), 2.0, 1e-12);
}

TEST(VelocityCorrelationFit, NoLengthFromFewerThanThreeBinsOrFromAGrowingC) {
  engine::VelocityCorrelation few(10.0, 40);
  fill(few, 1.0, 0.0, 0.1, [](int) { return 0.0; });  // two bins above 5 % of the first
  EXPECT_FALSE(few.fit_length(0.0));
  engine::VelocityCorrelation growing(10.0, 40);
  fill(growing, 1.0, 0.0, -3.0, [](int) { return 0.0; });
  EXPECT_FALSE(growing.fit_length(0.0));
  engine::VelocityCorrelation anticorrelated(10.0, 40);
  fill(anticorrelated, -1.0, 0.0, 1.0, [](int) { return 0.0; });  // c < 0 at the first bin
  EXPECT_FALSE(anticorrelated.fit_length(0.0));
}

}  // namespace
}  // namespace densa
