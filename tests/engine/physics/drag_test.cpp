// Stokes drag (docs/model.md, "Forces"): terminal velocity under a constant force and the
// exponential relaxation of a spinning sphere.
#include <gtest/gtest.h>

#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

engine::Parameters lone_sphere_params() {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.run.dt = 2e-3;
  p.run.force = true;
  return p;
}

TEST(Drag, TerminalVelocityIsForceOverStokesCoefficient) {
  engine::Parameters p = lone_sphere_params();
  const double a = 1.4, F = 0.3;
  std::vector<testing_support::Sphere> s(1);
  s[0].radius = a;
  s[0].position = {5, 5, 5};
  s[0].external_force = {0, F, 0};
  auto sim = testing_support::make_sim(p, s, 12.0);
  const double m = sim->particles().mass[0];
  const double zeta = 6 * M_PI * p.fluid.viscosity * a;
  const double tau = m / zeta;
  // u(t) = (F/zeta) (1 - exp(-t/tau)): check at t = tau (error bounded by dt/tau, the
  // half-step damping) and at t = 20 tau (terminal).
  while (sim->time() < tau - 1e-12) sim->step();
  EXPECT_NEAR(sim->particles().velocity[0].y, F / zeta * (1 - std::exp(-sim->time() / tau)),
              sim->dt() / tau * F / zeta);
  while (sim->time() < 20 * tau) sim->step();
  EXPECT_NEAR(sim->particles().velocity[0].y, F / zeta, 1e-6 * F / zeta);
  EXPECT_NEAR(sim->particles().velocity[0].x, 0.0, 1e-15);
}

TEST(Drag, RotationRelaxesWithRotationalStokesTime) {
  engine::Parameters p = lone_sphere_params();
  const double a = 1.0;
  std::vector<testing_support::Sphere> s(1);
  s[0].position = {5, 5, 5};
  s[0].omega = {0.0, 0.0, 2.0};
  auto sim = testing_support::make_sim(p, s, 12.0);
  const double I = sim->particles().inertia[0];
  const double tau = I / (8 * M_PI * p.fluid.viscosity * a * a * a);
  while (sim->time() < tau - 1e-12) sim->step();
  // The damping uses the half-step velocity: first order in dt/tau for a velocity-dependent
  // force, so the relative error is bounded by dt/tau (here 1.5e-3).
  const double expect = 2.0 * std::exp(-sim->time() / tau);
  EXPECT_NEAR(sim->particles().omega[0].z, expect, expect * sim->dt() / tau);
  EXPECT_GT(std::abs(sim->particles().omega[0].z - expect), 0.0);
}

TEST(Drag, ParticleAdvectedWithTheFlowFeelsNoDrag) {
  engine::Parameters p = lone_sphere_params();
  p.shear.rate = 1e-2;
  std::vector<testing_support::Sphere> s(1);
  s[0].position = {3, 7, 5};
  s[0].velocity = {p.shear.rate * 7, 0, 0};
  s[0].omega = {0, 0, -0.5 * p.shear.rate};
  auto sim = testing_support::make_sim(p, s, 12.0);
  EXPECT_NEAR(norm(sim->particles().force[0]), 0.0, 1e-15);
  EXPECT_NEAR(norm(sim->particles().torque[0]), 0.0, 1e-15);
}

}  // namespace
}  // namespace densa
