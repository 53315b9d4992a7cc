// The paper's observables on hand-built inputs with known answers: suspension temperature
// from block fluctuations and the velocity correlation length.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "engine/observables/suspension_temperature.hpp"
#include "engine/observables/velocity_correlation.hpp"

namespace densa {
namespace {

using engine::Vec3;

TEST(SuspensionTemperature, BlocksMovingWithKnownVelocitiesGiveKnownFluctuation) {
  // 2^3 blocks in a box of side 8; in every block two particles with velocities m +- d e_x
  // (the block mean m differs per block and must drop out): du = |d| in every block.
  const double L = 8.0;
  std::vector<Vec3> pos, vel;
  int b = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k, ++b) {
        const Vec3 c{(i + 0.5) * 4, (j + 0.5) * 4, (k + 0.5) * 4};
        const Vec3 mean{0.1 * b, -0.2 * b, 0.05};
        const double d = 0.01 * (1 + b);  // different fluctuation per block
        pos.push_back(c + Vec3{0.5, 0, 0});
        vel.push_back(mean + Vec3{d, 0, 0});
        pos.push_back(c - Vec3{0.5, 0, 0});
        vel.push_back(mean - Vec3{d, 0, 0});
      }
  const double du = engine::block_velocity_fluctuation(pos, vel, L, 2);
  // average over blocks of d_b = 0.01 (1 + b), b = 0..7 -> 0.045
  EXPECT_NEAR(du, 0.045, 1e-12);
  EXPECT_NEAR(engine::suspension_temperature(0.1, du, 1.0, 0.5), 0.1 * 0.045 / 0.5, 1e-14);
  // Uniform motion has no fluctuation.
  std::vector<Vec3> same(vel.size(), Vec3{1, 2, 3});
  EXPECT_NEAR(engine::block_velocity_fluctuation(pos, same, L, 2), 0.0, 1e-14);
}

// Samples of a Gaussian velocity field with covariance <u_a(r) u_b(r')> = delta_ab exp(-|r-r'|/l)
// (Cholesky factor of the covariance on random points); c(r) must decay with xi ~ l.
TEST(VelocityCorrelation, ExponentiallyCorrelatedFieldGivesItsLength) {
  const double L = 24.0, ell = 2.0;
  const int n = 350;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, L);
  std::normal_distribution<double> g(0, 1);
  engine::LeesEdwardsBox box(L, 0.0);
  std::vector<Vec3> pos(n);
  for (auto& r : pos) r = {u(rng), u(rng), u(rng)};
  Eigen::MatrixXd cov(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      cov(i, j) =
          std::exp(-norm(box.minimum_image(pos[i], pos[j]).r) / ell) + (i == j ? 1e-9 : 0.0);
  const Eigen::LLT<Eigen::MatrixXd> cholesky(cov);
  ASSERT_EQ(cholesky.info(), Eigen::Success);
  engine::VelocityCorrelation corr(0.5 * L, 24);
  for (int sample = 0; sample < 30; ++sample) {
    // Each component: u_a = L z with z independent standard normals, so <u_a u_a^T> = L L^T.
    Eigen::Matrix3Xd field(3, n);
    for (int a = 0; a < 3; ++a) {
      Eigen::VectorXd z(n);
      for (auto& x : z) x = g(rng);
      field.row(a) = (cholesky.matrixL() * z).transpose();
    }
    std::vector<Vec3> v(n);
    for (int i = 0; i < n; ++i) v[i] = {field(0, i), field(1, i), field(2, i)};
    corr.add_sample(pos, v, box);
  }
  const auto xi = corr.fit_length(0.5, 0.1);
  ASSERT_TRUE(xi);
  EXPECT_NEAR(*xi, ell, 0.2 * ell);
  EXPECT_NEAR(corr.mean_square(), 3.0, 0.3);
}

TEST(VelocityCorrelation, FitRecoversTheLengthOfAnExactExponential) {
  engine::VelocityCorrelation corr(10.0, 20);
  for (int b = 0; b < corr.bins(); ++b) {
    corr.sums()[b] = 5.0 * std::exp(-corr.bin_centre(b) / 1.7);
    corr.counts()[b] = 1.0;
  }
  EXPECT_NEAR(corr.fit_length(0.0, 0.01).value_or(0.0), 1.7, 1e-9);
}

}  // namespace
}  // namespace densa
