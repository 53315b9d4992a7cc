// Lubrication between unequal spheres against the leading near-contact terms of Jeffrey & Onishi
// (J. Fluid Mech. 139, 261, 1984; Kim & Karrila, Microhydrodynamics, ch. 11), in their
// normalisation: resistances over 6 pi eta a_1, lambda = a_2/a_1, xi = 2h/(a_1 + a_2),
//   X^A_11 = g1 / xi + O(ln xi),        g1 = 2 lambda^2 / (1 + lambda)^3,
//   Y^A_11 = g2 ln(1/xi) + O(1),        g2 = (4/15) lambda (2 + lambda + 2 lambda^2)/(1 +
//   lambda)^3.
// For two spheres moving apart with relative velocity du, the force on sphere 1 is
// -6 pi eta a_1 (X^A_11 (du.n) n + Y^A_11 du_t) to these orders (X^A_12 (1 + lambda)/2 =
// -X^A_11 at leading order). docs/model.md ("Forces") states the model's X_A and Y_A; here they
// are measured, through the kernel and through the pair pass of a two-sphere simulation.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/physics/pair_kernels.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

double g1_squeeze(double lambda) { return 2.0 * lambda * lambda / std::pow(1.0 + lambda, 3); }
double g2_shear(double lambda) {
  return 4.0 / 15.0 * lambda * (2.0 + lambda + 2.0 * lambda * lambda) / std::pow(1.0 + lambda, 3);
}

constexpr double kEta = 0.1;

// The resistances X_A, Y_A that the force of a pair shows, sphere i at +x of sphere j at gap h,
// from the kernel.
struct Resistances {
  double xa = 0.0, ya = 0.0;
};

Resistances kernel_resistances(double ai, double aj, double h) {
  const engine::LubricationModel m{kEta, 0.5, 1e-3};
  const auto g = engine::pair_geometry(Vec3{ai + aj + h, 0.0, 0.0}, ai, aj);
  const double un = 0.3, ut = -0.2;  // i moving away from j, and sliding along y
  engine::LubricationForce f;
  EXPECT_TRUE(engine::lubrication_force(engine::pair_constants(ai, aj, m), g, Vec3{un, ut, 0}, f));
  return Resistances{-f.squeeze.x / un, -f.shear.y / ut};
}

// The same through a simulation's pair pass: two spheres at rest in a quiescent fluid but for
// i's velocity; the pair force is the total force on i less its Stokes drag -6 pi eta a_i u_i.
Resistances pair_pass_resistances(double ai, double aj, double h) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.fluid.viscosity = kEta;
  p.system.radius_small = std::min(ai, aj);
  p.system.radius_large = std::max(ai, aj);
  p.run.sort_every = 0;  // the store keeps the spheres' order: i is particle 0
  const double L = 30.0, un = 0.3, ut = -0.2;
  std::vector<testing_support::Sphere> s(2);
  s[1].position = {10.0, 15.0, 15.0};
  s[0].position = {10.0 + ai + aj + h, 15.0, 15.0};
  s[0].radius = ai;
  s[1].radius = aj;
  s[0].velocity = {un, ut, 0.0};
  auto sim = testing_support::make_sim(p, s, L);
  const auto& q = sim->particles();
  const Vec3 f_pair = q.force[0] + (6.0 * M_PI * kEta * ai) * q.velocity[0];
  EXPECT_NEAR(norm(q.force[1] - (-1.0) * f_pair), 0.0, 1e-12 * norm(f_pair));  // pair on j
  return Resistances{-f_pair.x / un, -f_pair.y / ut};
}

// (a_i, a_j): equal spheres, the paper's 1 : 1.4 either way round, and 1 : 4.
const std::pair<double, double> kRadii[] = {{1.0, 1.0}, {1.0, 1.4}, {1.4, 1.0}, {0.5, 2.0}};

TEST(LubricationJeffreyOnishi, SqueezeIsTheLeadingTermOfXA11ForUnequalSpheres) {
  for (const auto& [ai, aj] : kRadii) {
    const double lambda = aj / ai;
    for (double h : {1e-3, 1e-2, 0.1}) {
      const double xi = 2.0 * h / (ai + aj);
      const double expected = 6.0 * M_PI * kEta * ai * g1_squeeze(lambda) / xi;
      EXPECT_NEAR(kernel_resistances(ai, aj, h).xa, expected, 1e-12 * expected)
          << ai << " " << aj << " h " << h;
      EXPECT_NEAR(pair_pass_resistances(ai, aj, h).xa, expected, 1e-9 * expected)
          << ai << " " << aj << " h " << h;
    }
  }
}

TEST(LubricationJeffreyOnishi, ShearHasTheLogarithmicCoefficientOfYA11ForUnequalSpheres) {
  for (const auto& [ai, aj] : kRadii) {
    const double lambda = aj / ai;
    const double coefficient = 6.0 * M_PI * kEta * ai * g2_shear(lambda);
    // The coefficient of ln(1/h): the difference between two gaps, free of the O(1) term.
    for (const auto& [h1, h2] : {std::pair{1e-3, 1e-2}, {2e-3, 0.2}}) {
      const double slope_kernel =
          (kernel_resistances(ai, aj, h1).ya - kernel_resistances(ai, aj, h2).ya) /
          std::log(h2 / h1);
      const double slope_pass =
          (pair_pass_resistances(ai, aj, h1).ya - pair_pass_resistances(ai, aj, h2).ya) /
          std::log(h2 / h1);
      EXPECT_NEAR(slope_kernel, coefficient, 1e-12 * coefficient) << ai << " " << aj;
      EXPECT_NEAR(slope_pass, coefficient, 1e-9 * coefficient) << ai << " " << aj;
    }
    // The O(1) term the model keeps: Y_A = coefficient ln(a'/h), which is the leading term
    // coefficient ln(1/xi) plus coefficient ln(2 a' / (a_i + a_j)) (zero for equal radii).
    const double a_min = std::min(ai, aj), h = 0.01;
    const double offset = coefficient * std::log(2.0 * a_min / (ai + aj));
    const double leading = coefficient * std::log((ai + aj) / (2.0 * h));
    EXPECT_NEAR(pair_pass_resistances(ai, aj, h).ya, leading + offset, 1e-9 * leading)
        << ai << " " << aj;
  }
}

TEST(LubricationJeffreyOnishi, TheTwoNormalisationsOfOnePairAgree) {
  // X^A_11 over 6 pi eta a_1 with lambda and X^A_22 over 6 pi eta a_2 with 1/lambda are the
  // same pair's resistance: the model's is symmetric in i and j.
  for (const auto& [ai, aj] : kRadii) {
    const double h = 0.02;
    const auto ij = kernel_resistances(ai, aj, h), ji = kernel_resistances(aj, ai, h);
    EXPECT_NEAR(ij.xa, ji.xa, 1e-13 * ij.xa);
    EXPECT_NEAR(ij.ya, ji.ya, 1e-13 * ij.ya);
    EXPECT_NEAR(ai * g1_squeeze(aj / ai), aj * g1_squeeze(ai / aj), 1e-15);
    EXPECT_NEAR(ai * g2_shear(aj / ai), aj * g2_shear(ai / aj), 1e-15);
  }
}

}  // namespace
}  // namespace densa
