// The swim stress sigma^a = -(1/V) sum dr_i (x) F^a_i (engine/observables/stress.hpp;
// docs/model.md, "Stress and observables"), dr_i the unwrapped displacement of active particle i
// since its run began: its index order, that it does not jump when a particle crosses a boundary,
// and that it does not depend on where the origin of the box is. (Its free-particle value:
// tests/engine/physics/free_swimmers_test.cpp.)
#include <gtest/gtest.h>

#include <cmath>

#include "engine/observables/stress.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Tensor3;
using engine::Vec3;

double max_abs_difference(const Tensor3& a, const Tensor3& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// One active sphere on a single long run through a sheared box, crossing x, y and z: at every
// step sigma^a[a][b] = -(1/V) dr_a F_b with dr its unwrapped displacement since the activity
// started (first index the displacement, second the force, as for the pair stresses), so it
// changes by no more than the step's own displacement allows, across every boundary.
TEST(SwimStress, IsTheUnwrappedRunDisplacementTimesTheForceAcrossEveryBoundary) {
  engine::Parameters p;
  p.shear.rate = 0.5;
  p.lubrication.enabled = false;
  p.active.fraction = 1.0;
  p.active.force = 3.0;
  p.active.persistence = 1e6;
  p.run.dt = 0.01;
  p.run.force = true;
  const double L = 10.0, volume = L * L * L;
  testing_support::Sphere s;
  s.position = {5.0, 5.0, 5.0};
  s.velocity = {p.shear.rate * 5.0, 0.0, 0.0};
  auto sim = testing_support::make_sim(p, {s}, L);
  sim->particles().active[0] = 1;
  sim->refresh();
  const auto& ps = sim->particles();
  const Vec3 start = sim->box().unwrap(ps.position[0], ps.image[0]);
  const Vec3 force = p.active.force * sim->activity().direction(0, 0.0);
  Tensor3 last = engine::compute_stress(*sim).active;
  Vec3 last_r = start;
  engine::PeriodicImage lowest, highest;
  for (int step = 1; step <= 3000; ++step) {
    sim->step();
    const Vec3 r = sim->box().unwrap(ps.position[0], ps.image[0]);
    const Tensor3 now = engine::compute_stress(*sim).active;
    const Vec3 dr = r - start;
    const double d[3] = {dr.x, dr.y, dr.z}, f[3] = {force.x, force.y, force.z};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        ASSERT_NEAR(now(a, b), -d[a] * f[b] / volume, 1e-12 * (1.0 + norm(dr)))
            << "step " << step << " [" << a << "][" << b << "]";
    ASSERT_LE(max_abs_difference(now, last), p.active.force * norm(r - last_r) / volume + 1e-12)
        << "step " << step;
    last = now;
    last_r = r;
    const engine::PeriodicImage& n = ps.image[0];
    lowest = {std::min(lowest.x, n.x), std::min(lowest.y, n.y), std::min(lowest.z, n.z)};
    highest = {std::max(highest.x, n.x), std::max(highest.y, n.y), std::max(highest.z, n.z)};
  }
  // It crossed the box in every direction (speed F_a / 6 pi eta a = 1.6 for 30 time units).
  EXPECT_GE(std::max(highest.x, -lowest.x), 1);
  EXPECT_GE(std::max(highest.y, -lowest.y), 1);
  EXPECT_GE(std::max(highest.z, -lowest.z), 1);
}

// The same suspension with its origin moved (every position shifted by d, wrapped): the same
// swim stress, to rounding. The virial of the wrapped positions, -(1/V) sum F^a (x) r_i,
// changes by -(1/V) (sum F^a) (x) d here, the active forces' sum being that of 30 random
// directions. Sheared, the shift is along x and z (the flow is not invariant under shifts in
// y); at rest, along all three.
TEST(SwimStress, DoesNotDependOnTheOriginOfTheBox) {
  for (double rate : {0.05, 0.0}) {
    SCOPED_TRACE(rate);
    engine::Parameters p;
    p.system.n = 60;
    p.system.phi = 0.45;
    p.shear.rate = rate;
    p.active.fraction = 0.5;
    p.active.force = 1.0;
    p.active.persistence = 0.2;
    const engine::Simulation packed(p);
    const double L = packed.box().length();
    const Vec3 d = rate > 0.0 ? Vec3{3.3, 0.0, 4.1} : Vec3{3.3, 2.7, 4.1};
    // Both from the packing with fresh clocks (the packing's have their runs' origins); the
    // shift leaves every velocity as it is (no y shift in shear).
    engine::ParticleStore same = packed.particles();
    same.tumble.clear();
    same.run_origin.clear();
    engine::ParticleStore moved = same;
    for (std::size_t i = 0; i < moved.size(); ++i) {
      Vec3 r = moved.position[i] + d, u{};
      engine::LeesEdwardsBox(L, rate).wrap(r, u);
      moved.position[i] = r;
    }
    engine::Simulation a(p, same, L), b(p, moved, L);
    a.refresh();
    b.refresh();
    a.run_steps(200);
    b.run_steps(200);
    const Tensor3 sa = engine::compute_stress(a).active, sb = engine::compute_stress(b).active;
    double scale = 0.0;
    for (int r = 0; r < 3; ++r) scale = std::max(scale, std::abs(sa(r, r)));
    ASSERT_GT(scale, 0.0);
    EXPECT_LT(max_abs_difference(sa, sb), 1e-7 * scale);
    // What the wrapped-position virial would differ by: far above that tolerance.
    Vec3 net{};
    for (std::size_t i = 0; i < a.particles().size(); ++i)
      if (a.particles().active[i])
        net += p.active.force * a.activity().direction(a.particles().id[i], a.time());
    EXPECT_GT(norm(net) * norm(d) / a.box().volume(), 1e3 * 1e-7 * scale);
  }
}

}  // namespace
}  // namespace densa
