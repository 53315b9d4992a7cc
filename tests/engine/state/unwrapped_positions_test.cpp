// Unwrapped positions and the non-affine displacement (docs/model.md, "Unwrapped positions"):
// a sphere driven across the x, y (Lees–Edwards) and z boundaries follows, unwrapped, the
// trajectory an independent integration in the unbounded sheared space gives; the image
// counts move with their particles when the store is sorted, and survive a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "engine/observables/stress.hpp"
#include "engine/state/particle_store.hpp"
#include "io/checkpoint.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

// One sphere in a sheared box of side 10 with a constant body force F_ext: in the unbounded
// space it obeys m du/dt = zeta (rate y x - u) + F_ext, integrated here with the engine's
// velocity Verlet (forces at the half-step velocity) in unbounded coordinates, no box at all.
// Its unwrapped position must follow that trajectory, across every boundary, and its
// non-affine displacement must be sum dt (u(n+1/2) - rate y(n) x).
TEST(UnwrappedPositions, FollowTheUnboundedTrajectoryAcrossXYAndZBoundaries) {
  engine::Parameters p;
  p.shear.rate = 0.5;
  p.lubrication.enabled = false;
  p.run.dt = 0.01;
  p.run.force = true;
  const double L = 10.0, rate = p.shear.rate, dt = p.run.dt;
  const double zeta = 6 * M_PI * p.fluid.viscosity;  // a = 1
  testing_support::Sphere s;
  s.position = {5.0, 5.0, 5.0};
  s.velocity = {rate * 5.0, 0.0, 0.0};
  s.omega = {0.0, 0.0, -0.5 * rate};
  // Terminal non-affine velocity (0.3, 1.5, -1.0): up through the top, later down through the
  // bottom, and through z = 0.
  s.external_force = zeta * Vec3{0.3, 1.5, -1.0};
  auto sim = testing_support::make_sim(p, {s}, L);
  const double m = sim->particles().mass[0];

  Vec3 r = s.position, u = s.velocity, f = s.external_force, nonaffine{};
  Vec3 ext = s.external_force;
  engine::PeriodicImage lowest, highest;
  double affine_x = 0.0;  // rate * integral of y dt, trapezoidal
  for (int step = 1; step <= 4000; ++step) {
    if (step == 1200) {  // turn round in y
      ext = zeta * Vec3{0.3, -2.5, -1.0};
      sim->particles().external_force[0] = ext;
    }
    const Vec3 half = u + (0.5 * dt / m) * f;
    nonaffine += dt * (half - Vec3{rate * r.y, 0.0, 0.0});
    const double y_before = r.y;
    r += dt * half;
    affine_x += rate * dt * 0.5 * (y_before + r.y);
    f = zeta * (Vec3{rate * r.y, 0.0, 0.0} - half) + ext;
    u = half + (0.5 * dt / m) * f;
    sim->step();

    const auto& ps = sim->particles();
    const Vec3 unwrapped = sim->box().unwrap(ps.position[0], ps.image[0]);
    ASSERT_LT(norm(unwrapped - r), 1e-9 * (1.0 + norm(r))) << "step " << step;
    const Vec3 engine_nonaffine = ps.nonaffine_before_build[0] + ps.displacement[0];
    ASSERT_LT(norm(engine_nonaffine - nonaffine), 1e-9 * (1.0 + norm(nonaffine)))
        << "step " << step;
    // The same as the unwrapped displacement less the affine advection, to the left-point sum's
    // rate dt |dy| / 2.
    const Vec3 definition = (r - s.position) - Vec3{affine_x, 0.0, 0.0};
    ASSERT_LT(norm(engine_nonaffine - definition),
              0.5 * rate * dt * std::abs(r.y - s.position.y) + 1e-9)
        << "step " << step;
    const engine::PeriodicImage& n = ps.image[0];
    lowest = {std::min(lowest.x, n.x), std::min(lowest.y, n.y), std::min(lowest.z, n.z)};
    highest = {std::max(highest.x, n.x), std::max(highest.y, n.y), std::max(highest.z, n.z)};
  }
  // It did cross: the top and the bottom, x many times (the shear), z downwards.
  EXPECT_GE(highest.y, 1);
  EXPECT_LE(lowest.y, -1);
  EXPECT_GE(highest.x - lowest.x, 3);
  EXPECT_LE(lowest.z, -2);
  EXPECT_GT(sim->neighbor_builds(), 20);  // the builds carried the displacement over
}

// The box alone: a wrap keeps unwrap(r, image) where it was, whichever faces r crosses and
// whatever the offset's turns; a later strain moves an image above with rate * L per unit time.
TEST(UnwrappedPositions, WrappingKeepsTheUnwrappedPosition) {
  const double L = 10.0, rate = 0.2;
  for (double strain : {0.0, 0.37, 2.37, 13.9}) {
    engine::LeesEdwardsBox box(L, rate);
    box.set_strain(strain);
    for (const Vec3& start : {Vec3{3, 10.05, 4}, Vec3{-0.1, -0.05, 10.2}, Vec3{25.5, 31.0, -12.0},
                              Vec3{9.99, -21.5, 0.5}}) {
      Vec3 r = start, u{0.1, 0.2, 0.3};
      engine::PeriodicImage image{4.0, -1.0, 2.0};
      engine::LeesEdwardsBox before = box;
      const Vec3 unwrapped = before.unwrap(r, image);
      box.wrap(r, u, image);
      EXPECT_GE(r.x, 0.0);
      EXPECT_LT(r.x, L);
      EXPECT_GE(r.y, 0.0);
      EXPECT_LT(r.y, L);
      EXPECT_GE(r.z, 0.0);
      EXPECT_LT(r.z, L);
      EXPECT_LT(norm(box.unwrap(r, image) - unwrapped), 1e-12 * (1.0 + norm(unwrapped)));
      // Later, at rest in its image, it is carried by that image's velocity image.y * rate * L.
      engine::LeesEdwardsBox later = box;
      later.set_strain(strain + 0.01);
      const Vec3 moved = later.unwrap(r, image) - box.unwrap(r, image);
      EXPECT_NEAR(moved.x, image.y * 0.01 * L, 1e-9);
      EXPECT_EQ(moved.y, 0.0);
      EXPECT_EQ(moved.z, 0.0);
    }
  }
}

TEST(UnwrappedPositions, MoveWithTheirParticlesWhenTheStoreIsSorted) {
  engine::ParticleStore store;
  store.resize(5);
  for (std::size_t k = 0; k < 5; ++k) {
    const auto x = static_cast<double>(k);
    store.id[k] = static_cast<std::int64_t>(k);
    store.image[k] = {x, 10 * x, 100 * x};
    store.nonaffine_before_build[k] = {x, 0.0, 0.0};
    store.run_origin[k] = {0.0, x, 0.0};
    store.tumble[k].index = 7 * store.id[k];
  }
  store.permute({3, 0, 4, 1, 2});
  for (std::size_t k = 0; k < 5; ++k) {
    const auto x = static_cast<double>(store.id[k]);
    EXPECT_EQ(store.image[k].x, x);
    EXPECT_EQ(store.image[k].y, 10 * x);
    EXPECT_EQ(store.image[k].z, 100 * x);
    EXPECT_EQ(store.nonaffine_before_build[k].x, x);
    EXPECT_EQ(store.run_origin[k].y, x);
    EXPECT_EQ(store.tumble[k].index, 7 * store.id[k]);
  }
}

// A sheared suspension of active spheres (Poisson clock, zero net force) crossing the
// boundaries, checkpointed halfway: the resumed run has bitwise the unwrapped positions,
// non-affine displacements, clocks and swim stress of the straight one.
TEST(UnwrappedPositions, ACheckpointResumesThemBitwise) {
  testing_support::ScratchDir dir("densa_unwrapped_");
  engine::Parameters p;
  p.system.n = 60;
  p.system.phi = 0.3;
  p.shear.rate = 0.2;
  p.shear.strain = 10.0;
  p.active.fraction = 0.5;
  p.active.force = 2.0;
  p.active.persistence = 0.1;
  p.active.clock = "poisson";
  p.active.zero_net_force = true;
  engine::Simulation straight(p);
  straight.run_steps(1000);
  io::RunState state;
  state.correlation = engine::VelocityCorrelation(1.0, 8);
  io::write_checkpoint(dir.path / "c.bin", straight, state);
  auto resumed = io::read_checkpoint(dir.path / "c.bin").sim;
  straight.run_steps(1000);
  resumed->run_steps(1000);
  const auto& a = straight.particles();
  const auto& b = resumed->particles();
  ASSERT_EQ(a.size(), b.size());
  int crossed = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vec3 ua = straight.box().unwrap(a.position[i], a.image[i]);
    const Vec3 ub = resumed->box().unwrap(b.position[i], b.image[i]);
    ASSERT_EQ(norm(ua - ub), 0.0);
    ASSERT_EQ(norm(a.nonaffine_before_build[i] - b.nonaffine_before_build[i]), 0.0);
    ASSERT_EQ(norm(a.displacement[i] - b.displacement[i]), 0.0);
    ASSERT_EQ(norm(a.run_origin[i] - b.run_origin[i]), 0.0);
    ASSERT_EQ(a.tumble[i].index, b.tumble[i].index);
    ASSERT_EQ(a.tumble[i].run_end, b.tumble[i].run_end);
    crossed += a.image[i].x != 0 || a.image[i].y != 0 || a.image[i].z != 0;
  }
  EXPECT_GT(crossed, 10);
  const auto sa = engine::compute_stress(straight).active;
  const auto sb = engine::compute_stress(*resumed).active;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(sa(r, c), sb(r, c));
  EXPECT_NE(sa(0, 0), 0.0);
}

// A checkpoint of format version 1 (tests/data/checkpoint_format1_active_n30.bin, written by
// densa before the unwrapping and the clocks were saved, from the .toml beside it) is read: its
// run goes on, the unwrapped positions counting from its positions.
TEST(UnwrappedPositions, AFormatOneCheckpointIsReadAndCountsFromItsPositions) {
  const auto file =
      std::filesystem::path(DENSA_SOURCE_DIR) / "tests/data" / "checkpoint_format1_active_n30.bin";
  auto loaded = io::read_checkpoint(file);
  engine::Simulation& sim = *loaded.sim;
  EXPECT_EQ(sim.params().active.clock, "fixed");
  EXPECT_FALSE(sim.params().active.zero_net_force);
  const auto& p = sim.particles();
  std::vector<Vec3> start(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(norm(sim.box().unwrap(p.position[i], p.image[i]) - p.position[i]), 0.0);
    start[static_cast<std::size_t>(p.id[i])] = p.position[i];
  }
  sim.run_steps(50);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 moved =
        sim.box().unwrap(p.position[i], p.image[i]) - start[static_cast<std::size_t>(p.id[i])];
    EXPECT_LT(norm(moved), 1.0);  // 50 steps: a fraction of a radius, not a box length
  }
}

}  // namespace
}  // namespace densa
