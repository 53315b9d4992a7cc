// Lubrication (docs/model.md, "Forces"): the shear term of equal spheres by hand (unequal radii
// against Jeffrey & Onishi: tests/engine/physics/lubrication_jeffrey_onishi_test.cpp), the approach
// of two spheres under a constant force against the analytic integral, and the properties every
// pair force must have (momentum, objectivity, dissipation).
#include <gtest/gtest.h>

#include <random>

#include "engine/physics/pair_kernels.hpp"
#include "engine/simulation.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

TEST(Lubrication, ShearForceHasLogarithmicResistance) {
  const double eta = 0.1, a = 1.0, h = 0.01;
  engine::LubricationModel m{eta, 0.5, 1e-3};
  const auto g = engine::pair_geometry(Vec3{2 * a + h, 0, 0}, a, a);
  engine::LubricationForce f;
  ASSERT_TRUE(engine::lubrication_force(engine::pair_constants(a, a, m), g, Vec3{0, 0.2, 0}, f));
  // beta = 1: 4 * 1 * (2 + 1 + 2) / (15 * 8) = 1/6
  const double ya = 6 * M_PI * eta * a / 6.0 * std::log(a / h);
  EXPECT_NEAR(f.shear.y, -ya * 0.2, 1e-12);
  EXPECT_NEAR(norm(f.squeeze), 0.0, 1e-15);
}

TEST(Lubrication, ShearPrefactorIsSymmetricInTheTwoRadii) {
  EXPECT_NEAR(engine::lubrication_shear_prefactor(0.1, 1.0, 1.4),
              engine::lubrication_shear_prefactor(0.1, 1.4, 1.0), 1e-14);
  EXPECT_NEAR(engine::lubrication_squeeze_prefactor(0.1, 1.0, 1.4),
              engine::lubrication_squeeze_prefactor(0.1, 1.4, 1.0), 1e-14);
}

TEST(Lubrication, CutoffAndRegularisation) {
  const double eta = 0.1, a = 1.0;
  engine::LubricationModel m{eta, 0.5, 1e-3};
  const auto c = engine::pair_constants(a, a, m);
  const double sq = engine::lubrication_squeeze_prefactor(eta, a, a);
  engine::LubricationForce f;
  // Beyond h_cut a' = 0.5: nothing.
  EXPECT_FALSE(engine::lubrication_force(c, engine::pair_geometry(Vec3{2.51, 0, 0}, a, a),
                                         Vec3{-1, 0, 0}, f));
  // Touching or overlapping: the gap is floored at h_min a', so the force is finite and equal.
  engine::LubricationForce f1, f2;
  ASSERT_TRUE(engine::lubrication_force(c, engine::pair_geometry(Vec3{2.0 - 1e-2, 0, 0}, a, a),
                                        Vec3{-1, 0, 0}, f1));
  ASSERT_TRUE(engine::lubrication_force(c, engine::pair_geometry(Vec3{2.0 + 1e-4, 0, 0}, a, a),
                                        Vec3{-1, 0, 0}, f2));
  EXPECT_NEAR(f1.squeeze.x, sq / 1e-3, 1e-9 * sq / 1e-3);
  EXPECT_NEAR(f1.squeeze.x, f2.squeeze.x, 1e-9 * f1.squeeze.x);
  // Just above the floor the kernel takes the general branch: continuous with the floor value.
  engine::LubricationForce f3;
  ASSERT_TRUE(engine::lubrication_force(
      c, engine::pair_geometry(Vec3{2.0 + 1e-3 * (1 + 1e-12), 0, 0}, a, a), Vec3{-1, 0, 0}, f3));
  EXPECT_NEAR(f3.squeeze.x, f1.squeeze.x, 1e-9 * f1.squeeze.x);
}

// Random pair geometry and velocities.
struct RandomPair {
  Vec3 ri, rj, ui, uj, wi, wj;
  double ai, aj;
};

RandomPair random_pair(std::mt19937_64& rng, double gap_lo, double gap_hi) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), gap(gap_lo, gap_hi);
  RandomPair p;
  p.ai = 1.0;
  p.aj = (rng() & 1) ? 1.4 : 1.0;
  Vec3 n{u(rng), u(rng), u(rng)};
  n = (1.0 / norm(n)) * n;
  p.ri = {u(rng), u(rng), u(rng)};
  p.rj = p.ri - (p.ai + p.aj + gap(rng)) * n;
  p.ui = {u(rng), u(rng), u(rng)};
  p.uj = {u(rng), u(rng), u(rng)};
  p.wi = {u(rng), u(rng), u(rng)};
  p.wj = {u(rng), u(rng), u(rng)};
  return p;
}

TEST(Lubrication, ConservesMomentumAndAngularMomentum) {
  std::mt19937_64 rng(7);
  engine::LubricationModel m{0.1, 0.5, 1e-3};
  for (int trial = 0; trial < 200; ++trial) {
    const RandomPair q = random_pair(rng, 1e-4, 0.45);
    const auto g = engine::pair_geometry(q.ri - q.rj, q.ai, q.aj);
    const Vec3 du = engine::surface_velocity_difference(g, q.ui - q.uj, q.wi, q.wj);
    engine::LubricationForce f;
    ASSERT_TRUE(engine::lubrication_force(engine::pair_constants(q.ai, q.aj, m), g, du, f));
    const Vec3 F = f.squeeze + f.shear;  // on i; -F on j
    const Vec3 Ti = -g.arm_i * cross(g.n, f.shear), Tj = -g.arm_j * cross(g.n, f.shear);
    const Vec3 L = cross(q.ri, F) + cross(q.rj, -F) + Ti + Tj;
    EXPECT_LT(norm(L), 1e-12 * (1.0 + norm(F)));
  }
}

TEST(Lubrication, RigidBodyMotionOfThePairGivesNoForce) {
  std::mt19937_64 rng(11);
  engine::LubricationModel m{0.1, 0.5, 1e-3};
  for (int trial = 0; trial < 200; ++trial) {
    RandomPair q = random_pair(rng, 1e-3, 0.45);
    const Vec3 U = q.ui, W = q.wi;  // rigid motion u = U + W x r, w = W
    q.ui = U + cross(W, q.ri);
    q.uj = U + cross(W, q.rj);
    const auto g = engine::pair_geometry(q.ri - q.rj, q.ai, q.aj);
    const Vec3 du = engine::surface_velocity_difference(g, q.ui - q.uj, W, W);
    EXPECT_LT(norm(du), 1e-13);
    engine::LubricationForce f;
    engine::lubrication_force(engine::pair_constants(q.ai, q.aj, m), g, du, f);
    EXPECT_LT(norm(f.squeeze + f.shear), 1e-10);
  }
}

// Over the whole range validate accepts, 0 < h_min < h_cut <= 1
// (tests/engine/physics/lubrication_inputs_test.cpp for the refusals): every pair, touching or
// apart up to the cutoff, dissipates.
TEST(Lubrication, DissipatesEnergyForEveryPairAndEveryAllowedCutoff) {
  std::mt19937_64 rng(13);
  const double h_cuts[] = {2e-3, 0.05, 0.5, 0.9, 1.0};
  for (const double h_cut : h_cuts) {
    for (const double h_min : {1e-6, 1e-3 * h_cut, 0.5 * h_cut, 0.999 * h_cut}) {
      engine::Parameters prm;
      prm.lubrication.h_cut = h_cut;
      prm.lubrication.h_min = h_min;
      ASSERT_NO_THROW(engine::Simulation::validate(prm)) << h_cut << " " << h_min;
      engine::LubricationModel m{0.1, h_cut, h_min};
      for (int trial = 0; trial < 200; ++trial) {
        // Gaps from overlapping to the cutoff (a' = 1 in random_pair).
        const RandomPair q = random_pair(rng, -0.01, h_cut);
        const auto c = engine::pair_constants(q.ai, q.aj, m);
        const auto g = engine::pair_geometry(q.ri - q.rj, q.ai, q.aj);
        double xa = 0.0, ya = 0.0;
        if (!engine::lubrication_resistances(c, g.h, xa, ya)) continue;
        EXPECT_GT(xa, 0.0) << h_cut << " " << h_min << " h " << g.h;
        EXPECT_GE(ya, 0.0) << h_cut << " " << h_min << " h " << g.h;
        const Vec3 du = engine::surface_velocity_difference(g, q.ui - q.uj, q.wi, q.wj);
        engine::LubricationForce f;
        engine::lubrication_force(c, g, du, f);
        const Vec3 F = f.squeeze + f.shear;
        const Vec3 Ti = -g.arm_i * cross(g.n, f.shear), Tj = -g.arm_j * cross(g.n, f.shear);
        // Power of the pair forces and torques on the two bodies.
        const double power = dot(F, q.ui - q.uj) + dot(Ti, q.wi) + dot(Tj, q.wj);
        EXPECT_LE(power, 1e-12 * (1.0 + xa + ya)) << h_cut << " " << h_min << " h " << g.h;
        EXPECT_NEAR(power, dot(F, du), 1e-10 * (1.0 + std::abs(power)));
      }
    }
  }
}

// Two equal spheres pushed together by +-F. Quasi-static force balance per sphere,
// F = (X_A(h) + 3 pi eta a) w with w = -dh/dt and X_A = (3/2) pi eta a^2 / h, integrates to
//   T(h0 -> h1) = [ (3/2) pi eta a^2 ln(h0/h1) + 3 pi eta a (h0 - h1) ] / F.
TEST(Lubrication, ApproachTimeUnderConstantForceMatchesAnalyticIntegral) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.system.density = 0.1;  // inertia negligible: m / X_A << approach time
  p.contact.friction = 0.0;
  p.run.dt = 2e-3;
  p.run.force = true;
  const double a = 1.0, eta = p.fluid.viscosity, F = 0.05, h0 = 0.4, h1 = 0.02;
  const double L = 20.0;
  std::vector<testing_support::Sphere> s(2);
  s[0].position = {L / 2 - (a + h0 / 2), L / 2, L / 2};
  s[1].position = {L / 2 + (a + h0 / 2), L / 2, L / 2};
  s[0].external_force = {F, 0, 0};
  s[1].external_force = {-F, 0, 0};
  auto sim = testing_support::make_sim(p, s, L);
  auto gap = [&]() {
    const auto& q = sim->particles();
    return norm(sim->box().minimum_image(q.position[0], q.position[1]).r) - 2 * a;
  };
  while (gap() > h1) sim->step();
  const double expected =
      (1.5 * M_PI * eta * a * a * std::log(h0 / h1) + 3 * M_PI * eta * a * (h0 - h1)) / F;
  EXPECT_NEAR(sim->time(), expected, 0.01 * expected);
}

}  // namespace
}  // namespace densa
