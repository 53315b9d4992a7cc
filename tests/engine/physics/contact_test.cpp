// Contact (docs/model.md, "Forces"): Hookean collisions (contact time, restitution with and without
// lubrication), the Coulomb limit, the tangential history kept in the tangent plane, and the
// pair-force properties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/errors.hpp"
#include "engine/physics/pair_kernels.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

struct Collision {
  double contact_time = 0.0;
  double restitution = 0.0;
};

// Two equal spheres meeting head-on at relative speed 2 v.
Collision head_on(bool lubrication, double viscosity) {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.fluid.viscosity = viscosity;
  p.lubrication.enabled = lubrication;
  p.contact.friction = 0.0;
  p.run.dt = 1e-4;
  p.run.force = true;
  const double v = 0.05, L = 20;
  std::vector<testing_support::Sphere> s(2);
  s[0].position = {L / 2 - 1.02, L / 2, L / 2};
  s[1].position = {L / 2 + 1.02, L / 2, L / 2};
  s[0].velocity = {v, 0, 0};
  s[1].velocity = {-v, 0, 0};
  auto sim = testing_support::make_sim(p, s, L);
  auto gap = [&]() {
    const auto& q = sim->particles();
    return norm(sim->box().minimum_image(q.position[0], q.position[1]).r) - 2.0;
  };
  double t_in = -1, t_out = -1, v_in = 0;
  while (sim->time() < 50.0) {
    const double before = gap();
    const double vrel = sim->particles().velocity[1].x - sim->particles().velocity[0].x;
    sim->step();
    const double after = gap();
    if (before >= 0 && after < 0 && t_in < 0) {
      t_in = sim->time();
      v_in = -vrel;
    }
    if (before < 0 && after >= 0 && t_in > 0) {
      t_out = sim->time();
      break;
    }
  }
  Collision c;
  if (t_in < 0 || t_out < 0) return c;  // never touched or never separated
  c.contact_time = t_out - t_in;
  c.restitution = (sim->particles().velocity[1].x - sim->particles().velocity[0].x) / v_in;
  return c;
}

TEST(Contact, HeadOnCollisionHasHookeanContactTime) {
  const Collision c = head_on(false, 1e-6);
  const double m = 4.0 / 3.0 * M_PI;
  const double expected = M_PI * std::sqrt(0.5 * m / 1e4);  // pi sqrt(m_eff / k_n)
  EXPECT_NEAR(c.contact_time, expected, 0.01 * expected);
  EXPECT_GT(c.restitution, 0.99);  // elastic spring, negligible drag
}

TEST(Contact, LubricationMakesTheCollisionInelastic) {
  const Collision dry = head_on(false, 0.01);
  const Collision wet = head_on(true, 0.01);
  ASSERT_GT(dry.restitution, 0.0);
  EXPECT_GT(dry.restitution, 0.95);
  // With h_min regularisation the squeeze film absorbs most of the impact.
  EXPECT_LT(wet.restitution, 0.9 * dry.restitution);
}

engine::PairGeometry touching(double overlap) {
  return engine::pair_geometry(Vec3{2.0 - overlap, 0, 0}, 1.0, 1.0);
}

TEST(Contact, CoulombSlidingNeverExceedsFrictionTimesNormalForce) {
  engine::ContactModel m{1e4, 1e4, 0.5};
  const auto g = touching(1e-3);
  Vec3 xi{};
  const Vec3 du{0, 1.0, 0.3};  // steady tangential slip
  for (int step = 0; step < 1000; ++step) {
    const auto f = engine::contact_force(m, g, du, 1e-3, xi);
    EXPECT_LE(norm(f.tangential), m.friction * norm(f.normal) * (1 + 1e-12));
    if (step > 100) {
      EXPECT_TRUE(f.sliding);
      EXPECT_NEAR(norm(f.tangential), m.friction * norm(f.normal), 1e-9);
    }
  }
}

TEST(Contact, SticksBelowTheCoulombLimit) {
  engine::ContactModel m{1e4, 1e4, 1.0};
  const auto g = touching(1e-2);  // F_n = 100
  Vec3 xi{};
  const Vec3 du{0, 1.0, 0};
  // 10 steps of 1e-3: xi = 1e-2, F_t = 100 = mu F_n at the last: still sticking before it.
  engine::ContactForce f;
  for (int step = 0; step < 5; ++step) f = engine::contact_force(m, g, du, 1e-3, xi);
  EXPECT_FALSE(f.sliding);
  EXPECT_NEAR(f.tangential.y, -1e4 * 5e-3, 1e-9);
  EXPECT_NEAR(norm(f.normal), 100.0, 1e-9);
}

TEST(Contact, FrictionlessContactHasNoTangentialForce) {
  engine::ContactModel m{1e4, 1e4, 0.0};
  Vec3 xi{1, 2, 3};
  const auto f = engine::contact_force(m, touching(1e-3), Vec3{0, 1, 0}, 1e-3, xi);
  EXPECT_EQ(norm(f.tangential), 0.0);
  EXPECT_EQ(norm(xi), 0.0);
}

TEST(Contact, TangentialHistoryIsRotatedIntoTheTangentPlane) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 100; ++k) {
    Vec3 n{u(rng), u(rng), u(rng)};
    n = (1.0 / norm(n)) * n;
    const Vec3 xi{u(rng), u(rng), u(rng)};
    const Vec3 r = engine::rotate_into_tangent_plane(xi, n);
    EXPECT_NEAR(dot(r, n), 0.0, 1e-14);
    EXPECT_NEAR(norm(r), norm(xi), 1e-14);
  }
}

// A stuck contact whose pair rotates rigidly about z through 0.2 rad: the surface velocity
// difference is zero (objectivity), so the spring grows by nothing, and it must turn with the
// pair (docs/model.md "Forces": kept in the tangent plane with its length). Its part in the
// plane of rotation, tangent t = z x n, follows t exactly (the projection onto the new tangent
// plane and the rescaling to the old length turn it by the step's angle); its part along the
// axis stays. A spring that did not turn would stay fixed in space, and after 0.2 rad a fifth
// of it would lie along n.
TEST(Contact, SpringFollowsAPairRotatingRigidly) {
  engine::ContactModel m{1e4, 1e4, 1.0};
  const double W = 0.1, dt = 1e-3, len = 5e-4;  // k_t len = mu_p k_n delta / 2
  const int steps = 2000;                       // W dt steps = 0.2 rad
  // In the plane of rotation (along t(0) = y), and tilted 45 degrees out of it.
  for (const double tilt : {0.0, M_PI / 4}) {
    Vec3 xi = len * Vec3{0, std::cos(tilt), std::sin(tilt)};
    double worst_in_plane = 0.0, worst_axial = 0.0, worst_normal = 0.0;
    for (int step = 1; step <= steps; ++step) {
      const double th = W * dt * step;
      const Vec3 n{std::cos(th), std::sin(th), 0};
      const Vec3 t{-std::sin(th), std::cos(th), 0};
      const Vec3 rij = (2.0 - 1e-3) * n;  // a sphere of radius 1 at 0 and one at rij
      const auto g = engine::pair_geometry(rij, 1.0, 1.0);
      const Vec3 w{0, 0, W};
      const Vec3 du = engine::surface_velocity_difference(g, cross(w, rij), w, w);
      ASSERT_LT(norm(du), 1e-15);
      const auto f = engine::contact_force(m, g, du, dt, xi);
      ASSERT_FALSE(f.sliding);
      EXPECT_NEAR(norm(f.tangential), m.kt * len, 1e-9 * m.kt * len);
      worst_normal = std::max(worst_normal, std::abs(dot(xi, n)) / len);
      if (tilt == 0.0) {
        worst_in_plane = std::max(worst_in_plane, norm(xi - len * t) / len);
      } else {
        // Each step's projection shortens the in-plane part by cos(W dt) before the rescaling:
        // the spring tilts towards the axis by O(W dt) of its angle per radian turned, here
        // (W dt)^2 / 4 per step, 5e-6 rad over the 0.2 rad.
        worst_in_plane = std::max(worst_in_plane, std::abs(dot(xi, t) / len - std::cos(tilt)));
        worst_axial = std::max(worst_axial, std::abs(xi.z / len - std::sin(tilt)));
      }
    }
    EXPECT_LT(worst_normal, 1e-12) << "tilt " << tilt;
    EXPECT_LT(worst_in_plane, tilt == 0.0 ? 1e-12 : 1e-5) << "tilt " << tilt;
    EXPECT_LT(worst_axial, 1e-5) << "tilt " << tilt;
  }
}

TEST(Contact, ConservesAngularMomentumAndDissipatesWhileSliding) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  engine::ContactModel m{1e4, 1e4, 0.3};
  for (int k = 0; k < 200; ++k) {
    Vec3 n{u(rng), u(rng), u(rng)};
    n = (1.0 / norm(n)) * n;
    const double ai = 1.0, aj = 1.4;
    const Vec3 ri{u(rng), u(rng), u(rng)};
    const Vec3 rj = ri - (ai + aj - 0.01) * n;
    const auto g = engine::pair_geometry(ri - rj, ai, aj);
    const Vec3 wi{u(rng), u(rng), u(rng)}, wj{u(rng), u(rng), u(rng)};
    const Vec3 dl{u(rng), u(rng), u(rng)};
    const Vec3 du = engine::surface_velocity_difference(g, dl, wi, wj);
    Vec3 xi{};
    engine::ContactForce f;
    for (int s = 0; s < 50; ++s) f = engine::contact_force(m, g, du, 0.1, xi);  // drive to sliding
    ASSERT_TRUE(f.sliding);
    const Vec3 F = f.normal + f.tangential;
    const Vec3 Ti = -g.arm_i * cross(g.n, f.tangential), Tj = -g.arm_j * cross(g.n, f.tangential);
    EXPECT_LT(norm(cross(ri, F) - cross(rj, F) + Ti + Tj), 1e-10);
    // Sliding friction opposes the slip: the tangential power is negative.
    EXPECT_LE(dot(f.tangential, du), 1e-12);
  }
}

}  // namespace
}  // namespace densa

namespace densa {
namespace {

// The contact part of a pair's force is not stored: the stress and the frames recompute it from
// the positions and the updated spring (ForceCompute::contact_forces). It must be the force the
// step applied, to the bit.
TEST(Contact, RecomputedContactForceIsTheForceTheStepApplied) {
  engine::Parameters p;
  p.shear.rate = 0.05;
  p.lubrication.enabled = false;  // the pair force is then the contact force alone
  p.contact.friction = 0.5;
  p.run.dt = 1e-3;
  p.run.force = true;
  const double L = 12.0;
  std::vector<testing_support::Sphere> s;
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> jitter(-0.003, 0.003), speed(-0.05, 0.05);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c) {
        testing_support::Sphere q;
        q.radius = (a + b + c) % 2 ? 1.4 : 1.0;
        // Neighbours along the axes are a small and a large sphere 0.01 into each other.
        q.position = {2.39 * a + 1.5 + jitter(rng), 2.39 * b + 1.5 + jitter(rng),
                      2.39 * c + 1.5 + jitter(rng)};
        q.velocity = {speed(rng), speed(rng), speed(rng)};
        s.push_back(q);
      }
  auto sim = testing_support::make_sim(p, s, L);
  int contacts = 0;
  for (int step = 0; step < 200; ++step) {
    sim->step();
    const auto& pf = sim->forces().pair_forces();
    for (std::size_t k = 0; k < sim->pairs().size(); ++k) {
      if (!(pf.state[k] & engine::kPairContact)) continue;
      ++contacts;
      const auto c = sim->forces().contact_forces(sim->particles(), sim->pairs(), sim->box(), k);
      const Vec3 f = c.normal + c.tangential;
      ASSERT_EQ(f.x, pf.sum[k].force.x);
      ASSERT_EQ(f.y, pf.sum[k].force.y);
      ASSERT_EQ(f.z, pf.sum[k].force.z);
    }
  }
  EXPECT_GT(contacts, 1000);
}

// The pair constants come from a 2x2 table by size class: a third radius is refused, naming
// the class, instead of being given another class's constants.
TEST(Contact, ThreeRadiiAreRefusedByTheSizeClassTable) {
  engine::Parameters p;
  p.run.force = true;
  std::vector<testing_support::Sphere> s(3);
  s[0].position = {2, 2, 2};
  s[1].position = {6, 2, 2};
  s[2].position = {2, 6, 2};
  s[1].radius = 1.2;
  s[2].radius = 1.4;  // both larger than a_min: both get size class 1
  EXPECT_THROW(testing_support::make_sim(p, s, 12.0), InputError);
}

}  // namespace
}  // namespace densa
