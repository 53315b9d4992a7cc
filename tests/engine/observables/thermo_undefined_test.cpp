// A thermo ratio without its denominator is undefined, NaN, never 0 (docs/model.md "Undefined
// values"): the viscosities at shear.rate = 0, mu, J and theta_s without a positive pressure, the
// sliding fraction without contacts.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/observables/suspension_temperature.hpp"
#include "engine/observables/thermo.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

// Two spheres far apart, moving with the flow: no pair, so P = 0 and no contact.
std::unique_ptr<engine::Simulation> two_apart(double rate) {
  engine::Parameters p;
  p.shear.rate = rate;
  std::vector<testing_support::Sphere> s(2);
  s[0].position = {2, 2, 2};
  s[1].position = {6, 6, 6};
  for (auto& sp : s) sp.velocity = {rate * sp.position.y, 0, 0};
  for (auto& sp : s) sp.omega = {0, 0, -0.5 * rate};
  return testing_support::make_sim(p, s, 11.0);
}

TEST(ThermoUndefined, RatiosOverAZeroPressureOrNoContactAreNaN) {
  const auto th = engine::compute_thermo(*two_apart(1e-3));
  EXPECT_EQ(th.pressure, 0.0);
  EXPECT_TRUE(std::isnan(th.mu));
  EXPECT_TRUE(std::isnan(th.J));
  EXPECT_TRUE(std::isnan(th.theta_s));
  EXPECT_TRUE(std::isnan(th.sliding_fraction));
  EXPECT_EQ(th.z, 0.0);  // a count, defined
  EXPECT_TRUE(std::isfinite(th.eta_r));
}

TEST(ThermoUndefined, ViscositiesWithoutShearAreNaN) {
  const auto th = engine::compute_thermo(*two_apart(0.0));
  EXPECT_TRUE(std::isnan(th.eta_r));
  EXPECT_TRUE(std::isnan(th.eta_r_contact));
  EXPECT_TRUE(std::isnan(th.eta_r_hydro));
  EXPECT_TRUE(std::isfinite(th.sigma_xy));  // the stress itself is defined
}

TEST(ThermoUndefined, SuspensionTemperatureNeedsAPositivePressureAndTwoParticlesInABlock) {
  EXPECT_TRUE(std::isnan(engine::suspension_temperature(0.1, 0.02, 1.0, 0.0)));
  EXPECT_TRUE(std::isnan(engine::suspension_temperature(0.1, 0.02, 1.0, -1e-3)));
  // One particle per block: no block fluctuation is defined.
  const std::vector<engine::Vec3> pos{{1, 1, 1}, {3, 3, 3}}, vel{{0, 0, 0}, {1, 0, 0}};
  EXPECT_TRUE(std::isnan(engine::block_velocity_fluctuation(pos, vel, 4.0, 2)));
}

}  // namespace
}  // namespace densa
