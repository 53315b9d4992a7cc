// Stress (docs/model.md, "Stress and observables") of hand-built configurations against hand
// computations.
#include <gtest/gtest.h>

#include "engine/observables/stress.hpp"
#include "engine/observables/thermo.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

TEST(Stress, ContactStressOfATouchingPairMatchesHandComputation) {
  engine::Parameters p;
  p.lubrication.enabled = false;
  p.shear.rate = 0.0;
  p.contact.friction = 0.0;
  const double L = 10.0, overlap = 0.01, d = 2.0 - overlap;
  const Vec3 n = (1.0 / std::sqrt(2.0)) * Vec3{1, 1, 0};
  std::vector<testing_support::Sphere> s(2);
  s[0].position = Vec3{5, 5, 5} + (0.5 * d) * n;
  s[1].position = Vec3{5, 5, 5} - (0.5 * d) * n;
  auto sim = testing_support::make_sim(p, s, L);
  const auto st = engine::compute_stress(*sim);
  // F on 0 = k_n delta n, r_01 = d n: sigma = -(1/V) d k_n delta n (x) n.
  const double f = p.contact.kn * overlap;
  const double expect = -d * f * 0.5 / (L * L * L);
  EXPECT_NEAR(st.contact(0, 1), expect, 1e-12);
  EXPECT_NEAR(st.contact(0, 0), expect, 1e-12);
  EXPECT_NEAR(st.contact(2, 2), 0.0, 1e-15);
  EXPECT_NEAR(st.hydro(0, 1), 0.0, 1e-15);
}

TEST(Stress, PairAcrossTheShearedBoundaryUsesTheMinimumImage) {
  engine::Parameters p;
  p.lubrication.enabled = false;
  p.shear.rate = 1e-3;
  p.contact.friction = 0.0;
  const double L = 10.0, overlap = 0.02;
  std::vector<testing_support::Sphere> s(2);
  // At strain 0.25 the offset is 2.5: particle 1 near the bottom, its image above particle 0.
  s[0].position = {4.0, 9.5, 5.0};
  s[1].position = {4.0 - 2.5, 9.5 + (2.0 - overlap) - L, 5.0};
  s[0].velocity = {p.shear.rate * s[0].position.y, 0, 0};
  s[1].velocity = {p.shear.rate * s[1].position.y, 0, 0};
  auto sim = std::make_unique<engine::Simulation>(p, testing_support::make_store(s, 1.0), L);
  sim->set_clock(0.25 / p.shear.rate, 0);
  sim->refresh();
  const auto st = engine::compute_stress(*sim);
  const double f = p.contact.kn * overlap, d = 2.0 - overlap;
  EXPECT_NEAR(st.contact(1, 1), -d * f / (L * L * L), 1e-9);
  EXPECT_NEAR(st.contact(0, 0), 0.0, 1e-12);
}

TEST(Stress, DragStressletGivesTheEinsteinViscosity) {
  // No pairs: eta_r = 1 + (5/2) phi exactly (the one-body stresslet, docs/model.md).
  engine::Parameters p;
  p.lubrication.enabled = false;
  std::vector<testing_support::Sphere> s(3);
  s[0].position = {2, 2, 2};
  s[1].position = {6, 6, 6};
  s[1].radius = 1.4;
  s[2].position = {2, 8, 6};
  const double L = 11.0;
  for (auto& sp : s) sp.velocity = {p.shear.rate * sp.position.y, 0, 0};
  for (auto& sp : s) sp.omega = {0, 0, -0.5 * p.shear.rate};
  auto sim = testing_support::make_sim(p, s, L);
  const double phi = 4.0 / 3.0 * M_PI * (1 + 1.4 * 1.4 * 1.4 + 1) / (L * L * L);
  const auto th = engine::compute_thermo(*sim);
  EXPECT_NEAR(th.eta_r, 1.0 + 2.5 * phi, 1e-12);
  EXPECT_NEAR(th.eta_r_contact, 0.0, 1e-15);
}

TEST(Stress, RheologyRatiosFollowFromTheStress) {
  engine::Parameters p;
  p.lubrication.enabled = false;
  p.contact.friction = 0.0;
  const double L = 10.0, overlap = 0.01, d = 2.0 - overlap;
  const Vec3 n = (1.0 / std::sqrt(2.0)) * Vec3{1, -1, 0};  // along the compressional axis
  std::vector<testing_support::Sphere> s(2);
  s[0].position = Vec3{5, 5, 5} + (0.5 * d) * n;
  s[1].position = Vec3{5, 5, 5} - (0.5 * d) * n;
  for (auto& sp : s) sp.velocity = {p.shear.rate * sp.position.y, 0, 0};
  for (auto& sp : s) sp.omega = {0, 0, -0.5 * p.shear.rate};
  auto sim = testing_support::make_sim(p, s, L);
  const auto th = engine::compute_thermo(*sim);
  const double V = L * L * L, f = p.contact.kn * overlap;
  // sigma^c = -(d f / V) n (x) n: xy = +d f/(2V), xx = yy = -d f/(2V)
  const double pressure = d * f / V / 3.0;  // -(xx + yy + zz)/3
  EXPECT_NEAR(th.pressure, pressure, 1e-12);
  EXPECT_NEAR(th.eta_r_contact, d * f / (2 * V) / (p.fluid.viscosity * p.shear.rate), 1e-9);
  EXPECT_NEAR(th.mu, th.sigma_xy / th.pressure, 1e-12);
  EXPECT_NEAR(th.J, p.fluid.viscosity * p.shear.rate / th.pressure, 1e-12);
  EXPECT_NEAR(th.z, 1.0, 0.0);  // one contact, two particles
  EXPECT_NEAR(th.N1, 0.0, 1e-12);
}

}  // namespace
}  // namespace densa
