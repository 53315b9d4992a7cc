// The engine's force pass (ForceCompute: batched pair loop, per-particle sums or per-pair records,
// threads' shares of the pair list) against the naive O(N^2) reference of
// tests/engine/force_pass/reference_force_pass.hpp, on a dense sheared state with springs in place,
// lubrication, activity and pairs through the sheared boundary, with 1 and 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "engine/force_pass/force_compute.hpp"
#include "engine/simulation.hpp"
#include "tests/engine/force_pass/reference_force_pass.hpp"

namespace densa {
namespace {

using engine::Vec3;
using testing_support::Springs;

// The engine's springs by ids, oriented as the reference keeps them.
Springs springs_of(const engine::ParticleStore& s, const engine::PairList& pairs) {
  Springs out;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Vec3& xi = pairs.history()[k];
    if (xi.x == 0.0 && xi.y == 0.0 && xi.z == 0.0) continue;
    const std::int64_t a = s.id[pairs.first()[k]], b = s.id[pairs.second()[k]];
    if (a < b) {
      out[{a, b}] = xi;
    } else {
      out[{b, a}] = -xi;
    }
  }
  return out;
}

struct Snapshot {
  engine::Parameters params;
  engine::ParticleStore particles;
  engine::PairList pairs;
  engine::Activity activity;
  engine::LeesEdwardsBox box;
  double time = 0.0, dt = 0.0;
};

// N = 500 bidisperse spheres at phi = 0.58, mu_p = 0.5 (so that some contacts slide), a third of
// them active, sheared for 400 steps (strain 0.008): the springs of the contacts the activity
// and the shear made are in place. Then every particle moves on by u dt, as the next step's
// drift would (wrapped through the sheared box at t + dt), so that each spring must be turned
// into its pair's new tangent plane.
// With `repulsion`, the double-layer repulsion on too, reaching past the lubrication cutoff
// (lambda = 0.1: h_R = 0.7 against h_cut a' = 0.5), with or without lubrication.
Snapshot dense_sheared_active_state(bool repulsion = false, bool lubrication = true) {
  engine::Parameters p;
  if (repulsion) {
    p.repulsion.force = 2.0;
    p.repulsion.length = 0.1;
  }
  p.lubrication.enabled = lubrication;
  p.system.n = 500;
  p.system.phi = 0.58;
  p.system.seed = 7;
  p.contact.friction = 0.5;
  p.shear.rate = 0.01;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  p.active.persistence = 0.2;
  omp_set_num_threads(1);
  engine::Simulation sim(p);
  sim.run_steps(400);
  Snapshot s{p, sim.particles(), sim.pairs(), sim.activity(), sim.box(), sim.time(), sim.dt()};
  s.time += s.dt;
  s.box.set_strain(p.shear.rate * s.time);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    s.particles.position[i] += s.dt * s.particles.velocity[i];
    s.box.wrap(s.particles.position[i], s.particles.velocity[i]);
  }
  return s;
}

// The largest |engine - reference| over the particles, each in units of the sum of the
// magnitudes of its terms (`scale`).
double worst_relative(const std::vector<Vec3>& engine, const std::vector<Vec3>& reference,
                      const std::vector<double>& scale) {
  double worst = 0.0;
  for (std::size_t i = 0; i < engine.size(); ++i)
    worst = std::max(worst, norm(engine[i] - reference[i]) / scale[i]);
  return worst;
}

// In units of the reference's rounding scales (ReferencePass::force_scale): rounding alone,
// the same formulas in another order (pair order against id order, u_i - u_j - image velocity
// against u_i - (u_j + image velocity), the batched logarithm against std::log), is a few times
// 1e-16. Measured (this test's output, `build/tests/densa_tests
// --gtest_filter='ReferenceForcePass.*'`): forces 4.4e-17, torques 4.7e-17, springs 4.7e-17,
// the same with 1 and 2 threads, with and without the pair detail. Errors put into the engine
// on purpose show here as: a torque of the wrong sign 1.9e-2; the image velocity of a pair
// through the sheared boundary left out 1.2e-3 (forces); lever arms a_i, a_j instead of l_i, l_j
// 8.6e-6 (forces); a Coulomb limit 1.001 mu_p k_n delta 3.7e-9 (forces).
constexpr double kTolerance = 1e-13;

TEST(ReferenceForcePass, EngineMatchesTheNaiveReferenceOnADenseShearedActiveState) {
  const Snapshot state = dense_sheared_active_state();
  const engine::ParticleStore& s = state.particles;
  const Springs before = springs_of(s, state.pairs);
  const testing_support::ReferencePass ref = testing_support::reference_force_pass(
      state.params, s, state.box.length(), state.time, state.dt, before, state.activity);
  // What the state exercises.
  EXPECT_GT(before.size(), 200u);
  EXPECT_GT(ref.contacts, 300);
  EXPECT_GT(ref.sliding, 10);
  EXPECT_GT(ref.unequal_contacts, 100);
  EXPECT_GT(ref.lubricated, 1000);
  EXPECT_GT(ref.lubricated - ref.lubricated_at_floor, 500);  // in the logarithmic range
  EXPECT_GT(ref.contacts_across_y, 5);
  EXPECT_GT(ref.lubricated_across_y, 20);
  EXPECT_EQ(ref.active, 150);
  EXPECT_GT(state.box.offset(), 0.05);
  std::cout << "reference: " << ref.contacts << " contacts (" << ref.sliding << " sliding, "
            << ref.contacts_across_y << " through the sheared boundary), " << ref.lubricated
            << " lubricated pairs (" << ref.lubricated_across_y << " through it), " << ref.active
            << " active particles, " << before.size() << " springs before\n";

  for (int threads : {1, 2})
    for (bool detail : {false, true}) {
      SCOPED_TRACE(::testing::Message() << threads << " threads, detail " << detail);
      omp_set_num_threads(threads);
      engine::ParticleStore p = s;
      engine::PairList pairs = state.pairs;
      engine::ForceCompute forces(state.params);
      const engine::ForceStats stats =
          forces.compute(p, pairs, state.box, state.activity, state.time, state.dt, 0.0, detail);
      ASSERT_TRUE(stats.finite);
      if (threads == 2) {
        EXPECT_GT(forces.pair_ranges().cut_particles(), 0u);  // shared by the two shares
      }
      const double f_err = worst_relative(p.force, ref.force, ref.force_scale);
      const double t_err = worst_relative(p.torque, ref.torque, ref.torque_scale);
      EXPECT_LT(f_err, kTolerance);
      EXPECT_LT(t_err, kTolerance);
      // The springs after the pass: the same pairs, the same vectors.
      const Springs after = springs_of(p, pairs);
      EXPECT_EQ(after.size(), ref.springs.size());
      double xi_err = 0.0;
      for (const auto& [key, xi] : ref.springs) {
        const auto found = after.find(key);
        if (xi.x == 0.0 && xi.y == 0.0 && xi.z == 0.0) continue;  // a spring of zero length
        ASSERT_NE(found, after.end()) << key.first << " " << key.second;
        xi_err = std::max(xi_err, norm(found->second - xi) / ref.spring_scale.at(key));
      }
      EXPECT_LT(xi_err, kTolerance);
      std::cout << threads << " threads, detail " << detail << ": forces " << f_err << ", torques "
                << t_err << ", springs " << xi_err << " of their scale\n";
    }
}

TEST(ReferenceForcePass, RepulsionMatchesTheNaiveReferenceWithAndWithoutLubrication) {
  for (bool lubrication : {true, false}) {
    SCOPED_TRACE(::testing::Message() << "lubrication " << lubrication);
    const Snapshot state = dense_sheared_active_state(true, lubrication);
    const engine::ParticleStore& s = state.particles;
    const Springs before = springs_of(s, state.pairs);
    const testing_support::ReferencePass ref = testing_support::reference_force_pass(
        state.params, s, state.box.length(), state.time, state.dt, before, state.activity);
    EXPECT_GT(ref.contacts, 100);
    EXPECT_GT(ref.repelled, 1000);
    EXPECT_GT(ref.repelled_beyond_lubrication, 100);  // the reach grown past h_cut a' (or contact)
    for (int threads : {1, 2})
      for (bool detail : {false, true}) {
        SCOPED_TRACE(::testing::Message() << threads << " threads, detail " << detail);
        omp_set_num_threads(threads);
        engine::ParticleStore p = s;
        engine::PairList pairs = state.pairs;
        engine::ForceCompute forces(state.params);
        const engine::ForceStats stats =
            forces.compute(p, pairs, state.box, state.activity, state.time, state.dt, 0.0, detail);
        ASSERT_TRUE(stats.finite);
        EXPECT_LT(worst_relative(p.force, ref.force, ref.force_scale), kTolerance);
        EXPECT_LT(worst_relative(p.torque, ref.torque, ref.torque_scale), kTolerance);
        std::size_t flagged = 0;
        for (std::uint8_t st : forces.pair_forces().state)
          flagged += (st & engine::kPairRepulsion) != 0;
        EXPECT_EQ(flagged, static_cast<std::size_t>(ref.repelled));
      }
  }
}

// The pass's closing half kick, u += (dt/2) F/m and w += (dt/2) T/I, from the reference forces.
TEST(ReferenceForcePass, TheClosingHalfKickUsesTheReferenceForces) {
  const Snapshot state = dense_sheared_active_state();
  const engine::ParticleStore& s = state.particles;
  const testing_support::ReferencePass ref =
      testing_support::reference_force_pass(state.params, s, state.box.length(), state.time,
                                            state.dt, springs_of(s, state.pairs), state.activity);
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    engine::ParticleStore p = s;
    engine::PairList pairs = state.pairs;
    engine::ForceCompute forces(state.params);
    const double half = 0.5 * state.dt;
    forces.compute(p, pairs, state.box, state.activity, state.time, state.dt, half, false);
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 du = p.velocity[i] - s.velocity[i] - (half / s.mass[i]) * ref.force[i];
      const Vec3 dw = p.omega[i] - s.omega[i] - (half / s.inertia[i]) * ref.torque[i];
      worst = std::max(worst, norm(du) / (half / s.mass[i] * ref.force_scale[i]));
      worst = std::max(worst, norm(dw) / (half / s.inertia[i] * ref.torque_scale[i]));
    }
    EXPECT_LT(worst, kTolerance) << threads << " threads";
  }
}

}  // namespace
}  // namespace densa
