// The torques of the pair pass on two unequal spheres (a_i = 1 at +x of a_j = 1.4), against the
// lever-arm torques computed by hand: a tangential force F_t on i acts at the point of the centre
// line between the surfaces, l_i = a_i d/(a_i + a_j) from i and l_j = a_j d/(a_i + a_j) from j
// (docs/model.md, "The lever arms"), so T_i = (-l_i n) x F_t and T_j = (l_j n) x (-F_t).
// Both ways the pass delivers its sums (per-pair records with the detail, per-particle sums
// without) are checked.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/force_pass/force_compute.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

constexpr double kAi = 1.0, kAj = 1.4, kL = 30.0;

// Sphere 0 (a_i) at +x of sphere 1 (a_j), centre distance d.
std::vector<testing_support::Sphere> pair_along_x(double d) {
  std::vector<testing_support::Sphere> s(2);
  s[1].position = {10.0, 15.0, 15.0};
  s[1].radius = kAj;
  s[0].position = {10.0 + d, 15.0, 15.0};
  s[0].radius = kAi;
  return s;
}

engine::Parameters quiescent(bool lubrication) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.lubrication.enabled = lubrication;
  p.run.sort_every = 0;  // the store keeps the spheres' order: i is particle 0
  return p;
}

void set_spring(engine::Simulation& sim, const Vec3& xi) {
  ASSERT_EQ(sim.pairs().size(), 1u);
  sim.pairs().history()[0] = xi;
  sim.refresh();
}

struct Expected {
  Vec3 force_i, torque_i, torque_j;
};

// The forces and torques of both spheres, as the refresh left them (the detail path) and as a
// pass without detail gives them, against the hand values.
void expect_pair(engine::Simulation& sim, const Expected& e, double tol) {
  auto check = [&](const char* path) {
    const auto& q = sim.particles();
    // The normal force k_n delta carries the rounding of delta = a_i + a_j - d.
    EXPECT_LT(norm(q.force[0] - e.force_i), tol * (1.0 + norm(e.force_i))) << path;
    EXPECT_LT(norm(q.torque[0] - e.torque_i), tol) << path << ": T_i = (" << q.torque[0].x << ", "
                                                   << q.torque[0].y << ", " << q.torque[0].z << ")";
    EXPECT_LT(norm(q.torque[1] - e.torque_j), tol) << path << ": T_j = (" << q.torque[1].x << ", "
                                                   << q.torque[1].y << ", " << q.torque[1].z << ")";
  };
  check("with detail");
  engine::ForceCompute pass(sim.params());
  pass.compute(sim.particles(), sim.pairs(), sim.box(), sim.activity(), sim.time(), 0.0, 0.0,
               false);
  check("without detail");
}

TEST(PairTorque, ContactFrictionTorquesOnUnequalSpheres) {
  const double delta = 0.01, d = kAi + kAj - delta;
  auto sim = testing_support::make_sim(quiescent(false), pair_along_x(d), kL);
  // A spring xi = (0, 1e-4, 2e-4) in the tangent plane of n = x: F_t on i = -k_t xi = (0, -1, -2),
  // under the Coulomb limit mu_p k_n delta = 100.
  set_spring(*sim, Vec3{0.0, 1e-4, 2e-4});
  const double li = kAi * d / (kAi + kAj), lj = kAj * d / (kAi + kAj);
  // (-l_i x) x (0, -1, -2) = -l_i (0, 2, -1);  (l_j x) x (0, 1, 2) = l_j (0, -2, 1).
  Expected e;
  e.force_i = {1e4 * delta, -1.0, -2.0};
  e.torque_i = {0.0, -2.0 * li, li};
  e.torque_j = {0.0, -2.0 * lj, lj};
  EXPECT_NEAR(li, 0.99583333333333333, 1e-15);
  EXPECT_NEAR(lj, 1.39416666666666667, 1e-15);
  expect_pair(*sim, e, 1e-12);
}

// Y_A of the pair at gap h over 6 pi eta a_i ln(1/h) (a' = 1): the Jeffrey-Onishi coefficient
// (4/15) beta (2 + beta + 2 beta^2)/(1 + beta)^3 at beta = 1.4.
double shear_coefficient() {
  const double b = kAj / kAi;
  return 4.0 / 15.0 * b * (2.0 + b + 2.0 * b * b) / std::pow(1.0 + b, 3);
}

TEST(PairTorque, LubricationShearTorquesOnUnequalSpheres) {
  const double h = 0.05, d = kAi + kAj + h;
  engine::Parameters p = quiescent(true);
  const double eta = p.fluid.viscosity;
  auto spheres = pair_along_x(d);
  // i slides along +y and both spin about z.
  spheres[0].velocity = {0.0, 0.2, 0.0};
  spheres[0].omega = {0.0, 0.0, 0.3};
  spheres[1].omega = {0.0, 0.0, -0.1};
  auto sim = testing_support::make_sim(p, spheres, kL);
  const double li = kAi * d / (kAi + kAj), lj = kAj * d / (kAi + kAj);
  // Surface velocities at the centre-line point: i's 0.2 y + 0.3 z x (-l_i x) = (0.2 - 0.3 l_i) y,
  // j's -0.1 z x (l_j x) = -0.1 l_j y.
  const double du = 0.2 - 0.3 * li + 0.1 * lj;
  const double ya = 6.0 * M_PI * eta * kAi * shear_coefficient() * std::log(1.0 / h);
  const double ft = -ya * du;  // F_t on i, along y
  Expected e;
  // Pair force plus the Stokes drag -6 pi eta a u, pair torques plus -8 pi eta a^3 w.
  e.force_i = Vec3{0.0, ft, 0.0} - (6.0 * M_PI * eta * kAi) * spheres[0].velocity;
  e.torque_i =
      Vec3{0.0, 0.0, li * (-ft)} - (8.0 * M_PI * eta * std::pow(kAi, 3)) * spheres[0].omega;
  e.torque_j =
      Vec3{0.0, 0.0, lj * (-ft)} - (8.0 * M_PI * eta * std::pow(kAj, 3)) * spheres[1].omega;
  expect_pair(*sim, e, 1e-12);
}

TEST(PairTorque, TouchingPairAddsSpringAndLubricationTorques) {
  // In contact the lubrication acts at the floor gap h_min a' = 1e-3, beside the spring.
  const double delta = 0.01, d = kAi + kAj - delta;
  engine::Parameters p = quiescent(true);
  const double eta = p.fluid.viscosity;
  auto spheres = pair_along_x(d);
  spheres[1].velocity = {0.0, 0.0, 0.05};  // j slides along +z
  auto sim = testing_support::make_sim(p, spheres, kL);
  set_spring(*sim, Vec3{0.0, 0.0, -3e-4});
  const double li = kAi * d / (kAi + kAj), lj = kAj * d / (kAi + kAj);
  const double ya = 6.0 * M_PI * eta * kAi * shear_coefficient() * std::log(1.0 / 1e-3);
  // du = u_i - u_j = -0.05 z: lubrication on i +0.05 ya z; spring on i -k_t xi = +3 z.
  const double ft = 0.05 * ya + 3.0;
  Expected e;
  e.force_i = {1e4 * delta, 0.0, ft};
  // (-l_i x) x (ft z) = l_i ft y;  (l_j x) x (-ft z) = l_j ft y.
  e.torque_i = {0.0, li * ft, 0.0};
  e.torque_j = {0.0, lj * ft, 0.0};
  expect_pair(*sim, e, 1e-11);
}

}  // namespace
}  // namespace densa
