// Run-and-tumble activity (docs/model.md, "Forces" and "Activity"): terminal speed, ballistic and
// diffusive mean-squared displacement, the active fraction, isotropy, the start strain and the
// phase options.
#include <gtest/gtest.h>

#include "engine/physics/activity.hpp"
#include "engine/physics/counter_rng.hpp"
#include "engine/state/particle_store.hpp"
#include "tests/support/test_helpers.hpp"

namespace densa {
namespace {

using engine::Vec3;

TEST(Activity, ChoosesRoundCaNParticlesFromTheSeed) {
  for (double ca : {0.0, 0.1, 0.3, 0.55, 1.0}) {
    engine::ActiveParams a;
    a.fraction = ca;
    a.force = 1.0;
    engine::Activity act(a, 7, 1e-3);
    const auto chosen = act.choose_active(1000);
    int count = 0;
    for (auto c : chosen) count += c;
    EXPECT_EQ(count, static_cast<int>(std::llround(ca * 1000)));
    EXPECT_EQ(chosen, engine::Activity(a, 7, 1e-3).choose_active(1000));
  }
  engine::ActiveParams a;
  a.fraction = 0.3;
  a.force = 1.0;
  EXPECT_NE(engine::Activity(a, 1, 0).choose_active(1000),
            engine::Activity(a, 2, 0).choose_active(1000));
}

TEST(Activity, DirectionsAreUniformOnTheSphere) {
  const int n = 40000;
  Vec3 mean{};
  double zz = 0, xy = 0;
  for (int k = 0; k < n; ++k) {
    const Vec3 e = engine::counter_unit_vector(3, engine::RngStream::direction,
                                               static_cast<std::uint64_t>(k % 97),
                                               static_cast<std::uint64_t>(k / 97));
    ASSERT_NEAR(norm(e), 1.0, 1e-12);
    mean += e;
    zz += e.z * e.z;
    xy += e.x * e.y;
  }
  mean *= 1.0 / n;
  EXPECT_LT(norm(mean), 4.0 / std::sqrt(3.0 * n) * 1.5);
  EXPECT_NEAR(zz / n, 1.0 / 3.0, 0.01);
  EXPECT_NEAR(xy / n, 0.0, 0.01);
}

TEST(Activity, DirectionChangesExactlyAtTumbleTimes) {
  engine::ActiveParams a;
  a.fraction = 1;
  a.force = 1;
  a.persistence = 0.5;
  a.phase = "synchronous";
  engine::Activity act(a, 9, 0.0);
  EXPECT_EQ(act.tumble_index(4, 0.49), 0);
  EXPECT_EQ(act.tumble_index(4, 0.5), 1);
  EXPECT_EQ(norm(act.direction(4, 0.1) - act.direction(4, 0.4)), 0.0);
  EXPECT_GT(norm(act.direction(4, 0.4) - act.direction(4, 0.6)), 0.0);
  a.phase = "random";
  engine::Activity rnd(a, 9, 0.0);
  // Random phases: at t = 0 the particles are at different points of their run.
  int differ = 0;
  for (int id = 0; id < 100; ++id)
    differ += rnd.tumble_index(id, 0.25) != rnd.tumble_index(0, 0.25);
  EXPECT_GT(differ, 20);
}

// The force loop's per-particle clock (engine/physics/tumble_clock.hpp) gives bitwise the direction
// of the stateless formula at every step, for both clocks, also after the store is sorted and the
// clocks move with their particles; direction_at() gives it without moving the clock, and a
// tumble, and only a tumble, sets the run's origin.
TEST(Activity, TumbleClocksInTheStoreGiveTheStatelessDirections) {
  for (const char* clock : {"fixed", "poisson"}) {
    SCOPED_TRACE(clock);
    engine::ActiveParams a;
    a.fraction = 1;
    a.force = 1;
    a.persistence = 0.3;
    a.clock = clock;
    engine::Activity act(a, 5, 0.0);
    engine::ParticleStore store;
    store.resize(40);
    for (std::size_t k = 0; k < store.size(); ++k) store.id[k] = static_cast<std::int64_t>(k);
    std::vector<std::uint32_t> reverse(store.size());
    for (std::size_t k = 0; k < reverse.size(); ++k)
      reverse[k] = static_cast<std::uint32_t>(reverse.size() - 1 - k);
    int changes = 0;
    for (int step = 0; step <= 400; ++step) {
      const double t = 0.005 * step;
      const double runs = act.runs_since_start(t);
      if (step == 200) store.permute(reverse);
      for (std::size_t k = 0; k < store.size(); ++k) {
        const std::int64_t before = store.tumble[k].index;
        const Vec3 peek = act.direction_at(store.id[k], runs, store.tumble[k]);
        ASSERT_EQ(store.tumble[k].index, before);
        const Vec3 origin_before = store.run_origin[k];
        const Vec3 here{t, static_cast<double>(store.id[k]), 1.0};
        const Vec3 e = act.run_direction(store.id[k], runs, store.tumble[k], store.run_origin[k],
                                         [&] { return here; });
        const Vec3 ref = act.direction(store.id[k], t);
        ASSERT_EQ(e.x, ref.x);
        ASSERT_EQ(e.y, ref.y);
        ASSERT_EQ(e.z, ref.z);
        ASSERT_EQ(peek.x, ref.x);
        ASSERT_EQ(peek.y, ref.y);
        ASSERT_EQ(peek.z, ref.z);
        ASSERT_EQ(store.tumble[k].index, act.tumble_index(store.id[k], t));
        const bool tumbled = store.tumble[k].index != before;
        ASSERT_EQ(norm(store.run_origin[k] - (tumbled ? here : origin_before)), 0.0);
        changes += step > 0 && tumbled;
      }
    }
    EXPECT_GT(changes, 40 * 5);  // about 2 / 0.3 tumbles per particle
  }
}

engine::Parameters free_swimmers() {
  engine::Parameters p;
  p.shear.rate = 0.0;
  p.system.density = 0.01;  // m / (6 pi eta a) = 0.022 << tau_p
  p.active.fraction = 1.0;
  p.active.force = 1.0;
  p.active.persistence = 1.0;
  p.run.dt = 2e-3;
  p.run.force = true;
  return p;
}

TEST(Activity, LoneActiveSphereReachesTheStokesSpeed) {
  engine::Parameters p = free_swimmers();
  p.active.persistence = 1e6;
  auto spheres = testing_support::cubic_lattice(1, 10.0);
  auto sim = testing_support::make_sim(p, spheres, 10.0);
  sim->particles().active[0] = 1;
  sim->run_steps(2000);
  const double v0 = p.active.force / (6 * M_PI * p.fluid.viscosity * 1.0);
  EXPECT_NEAR(norm(sim->particles().velocity[0]), v0, 1e-6 * v0);
}

// For a fixed tau clock with a uniformly random phase, <e(0).e(s)> = max(0, 1 - s/tau), so
//   MSD(t) = v0^2 (t^2 - t^3 / (3 tau))      for t <= tau   (ballistic at t << tau)
//   MSD(t) = v0^2 (tau t - tau^2 / 3)         for t >= tau   (diffusive, D = v0^2 tau / 6)
// with v0 = F_a / (6 pi eta a), inertia neglected.
TEST(Activity, FreeRunAndTumbleIsBallisticThenDiffusive) {
  engine::Parameters p = free_swimmers();
  const int per_side = 10;
  const double spacing = 12.0, L = per_side * spacing;
  auto sim = testing_support::make_sim(p, testing_support::cubic_lattice(per_side, spacing), L);
  for (auto& a : sim->particles().active) a = 1;
  sim->refresh();
  const std::size_t n = sim->particles().size();
  // Indexed by particle id: the spatial sort may reorder the store.
  auto by_id = [&]() {
    std::vector<Vec3> v(n);
    for (std::size_t i = 0; i < n; ++i)
      v[static_cast<std::size_t>(sim->particles().id[i])] = sim->particles().position[i];
    return v;
  };
  // Let the velocities settle first (inertia time m / 6 pi eta a = 0.022): the random phases
  // make the run-and-tumble process stationary, so MSD is measured from t0 = 1.
  while (sim->time() < 1.0 - 1e-9) sim->step();
  std::vector<Vec3> unwrapped = by_id(), last = unwrapped;
  const auto origin = unwrapped;
  const double t0 = sim->time();
  const double v0 = p.active.force / (6 * M_PI * p.fluid.viscosity);
  const double tau = p.active.persistence;
  auto msd = [&]() {
    double s = 0;
    for (std::size_t i = 0; i < n; ++i) s += norm2(unwrapped[i] - origin[i]);
    return s / static_cast<double>(n);
  };
  auto advance_to = [&](double t) {
    while (sim->time() < t - 1e-9) {
      sim->step();
      const auto now = by_id();
      for (std::size_t i = 0; i < n; ++i) {
        unwrapped[i] += sim->box().minimum_image(now[i], last[i]).r;
        last[i] = now[i];
      }
    }
  };
  advance_to(t0 + 0.2);
  const double t1 = sim->time() - t0;
  EXPECT_NEAR(msd(), v0 * v0 * (t1 * t1 - t1 * t1 * t1 / (3 * tau)), 0.08 * v0 * v0 * t1 * t1);
  advance_to(t0 + 20.0);
  const double t2 = sim->time() - t0;
  const double expect = v0 * v0 * (tau * t2 - tau * tau / 3);
  EXPECT_NEAR(msd(), expect, 0.1 * expect);
  // Diffusive, not ballistic: far below v0^2 t^2.
  EXPECT_LT(msd(), 0.2 * v0 * v0 * t2 * t2);
}

TEST(Activity, SwitchesOnAtTheStartStrain) {
  engine::Parameters p;
  p.shear.rate = 1e-2;
  p.active.fraction = 1.0;
  p.active.force = 2.0;
  p.active.start_strain = 0.01;  // t_on = 1
  p.run.dt = 1e-3;
  p.run.force = true;
  auto spheres = testing_support::cubic_lattice(2, 6.0);
  for (auto& s : spheres) s.velocity = {p.shear.rate * s.position.y, 0, 0};
  for (auto& s : spheres) s.omega = {0, 0, -0.5 * p.shear.rate};
  auto sim = testing_support::make_sim(p, spheres, 12.0);
  for (auto& a : sim->particles().active) a = 1;
  sim->refresh();
  while (sim->time() < 0.99) {
    sim->step();
    for (const auto& f : sim->particles().force) ASSERT_LT(norm(f), 1e-9);
  }
  while (sim->time() < 1.001) sim->step();
  for (const auto& f : sim->particles().force) EXPECT_GT(norm(f), 1.0);
}

}  // namespace
}  // namespace densa
