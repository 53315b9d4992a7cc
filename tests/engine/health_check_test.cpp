// A force evaluation that goes wrong stops the step with a diagnostic that says where: a
// non-finite force names a particle (or its pair), with or without the per-pair detail (without
// it the pairs keep no records, engine/force_pass/pair_forces.hpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"

namespace densa {
namespace {

engine::Simulation small_sheared_system(bool detail) {
  omp_set_num_threads(2);
  engine::Parameters p;
  p.system.n = 300;
  p.system.phi = 0.5;
  engine::Simulation sim(p);
  sim.set_pair_detail(detail);
  sim.run_steps(3);
  return sim;
}

std::string failure_of_next_step(engine::Simulation& sim) {
  try {
    sim.step();
  } catch (const PhysicsError& e) {
    return e.what();
  }
  return "no failure";
}

// A NaN that no pair produced (here an external force): the particle is named, with or without
// the detail.
TEST(HealthCheck, NonFiniteOneBodyForceNamesTheParticle) {
  for (bool detail : {true, false}) {
    engine::Simulation sim = small_sheared_system(detail);
    const std::size_t k = 17;
    sim.particles().external_force[k].y = std::numeric_limits<double>::quiet_NaN();
    const std::string id = std::to_string(sim.particles().id[k]);
    const std::string what = failure_of_next_step(sim);
    EXPECT_NE(what.find("non-finite force at step 4"), std::string::npos) << what;
    EXPECT_NE(what.find("on particle " + id + " at ("), std::string::npos) << detail << what;
  }
}

// A velocity that is not a number after the half kick (here from an infinite force left from the
// last evaluation: infinity times dt/2m) stops the step before the images, the cell list and the
// pair list see the position, and names the particle.
TEST(HealthCheck, NonFiniteMotionAfterTheDriftNamesTheParticle) {
  engine::Simulation sim = small_sheared_system(false);
  const std::size_t k = 23;
  sim.particles().force[k].x = std::numeric_limits<double>::infinity();
  const std::string id = std::to_string(sim.particles().id[k]);
  const std::string what = failure_of_next_step(sim);
  EXPECT_NE(what.find("non-finite motion at step 4"), std::string::npos) << what;
  EXPECT_NE(what.find("after the drift: particle " + id + " at ("), std::string::npos) << what;
  EXPECT_NE(what.find("with velocity (inf,"), std::string::npos) << what;
}

// A NaN in a pair's force (a NaN spin, through the lubrication shear): with the detail the pair
// is named; without, a particle of that pair (the first with a non-finite force).
TEST(HealthCheck, NonFinitePairForceNamesThePairOrItsParticle) {
  for (bool detail : {true, false}) {
    engine::Simulation sim = small_sheared_system(detail);
    // A particle with partners in lubrication range.
    const auto& pf = sim.forces().pair_forces();
    std::size_t k = 0;
    while (k < sim.pairs().size() && pf.state[k] == engine::kPairApart) ++k;
    ASSERT_LT(k, sim.pairs().size());
    const auto i = sim.pairs().first()[k];
    sim.particles().omega[i].z = std::numeric_limits<double>::quiet_NaN();
    const std::string id = std::to_string(sim.particles().id[i]);
    const std::string what = failure_of_next_step(sim);
    EXPECT_NE(what.find("non-finite force at step 4"), std::string::npos) << what;
    EXPECT_NE(what.find(detail ? "worst pair: particles " : "on particle "), std::string::npos)
        << detail << what;
    if (detail) {
      EXPECT_NE(what.find(id), std::string::npos) << what;
    }
  }
}

// Inside a batch of steps (Simulation::run_steps) each particle pass also takes the next step's
// drift; a step that fails reads as it would one step at a time: the same message, and, for too
// large an overlap, the same state (the pass then takes no drift).
TEST(HealthCheck, AFailureInsideABatchReadsAsStepByStep) {
  auto failure = [](engine::Simulation& sim, bool batch) -> std::string {
    try {
      if (batch) {
        sim.run_steps(40, false);
      } else {
        for (int k = 0; k < 40; ++k) sim.step();
      }
    } catch (const PhysicsError& e) {
      return e.what();
    }
    return "no failure";
  };
  for (int threads : {1, 2}) {
    // A one-body force that is not a number, from the fourth step on.
    {
      engine::Simulation a = small_sheared_system(false), b = small_sheared_system(false);
      omp_set_num_threads(threads);
      a.particles().external_force[17].y = std::numeric_limits<double>::quiet_NaN();
      b.particles().external_force[17].y = std::numeric_limits<double>::quiet_NaN();
      const std::string in_batch = failure(a, true), alone = failure(b, false);
      EXPECT_NE(in_batch.find("non-finite force at step 4"), std::string::npos) << in_batch;
      EXPECT_EQ(in_batch, alone);
    }
    // An overlap beyond run.max_overlap, set just above the largest at the start.
    {
      omp_set_num_threads(threads);
      engine::Parameters p;
      p.system.n = 300;
      p.system.phi = 0.6;
      p.shear.rate = 0.05;
      p.run.max_overlap = 2e-3;
      engine::Simulation a(p), b(p);
      a.set_pair_detail(false);
      b.set_pair_detail(false);
      const std::string in_batch = failure(a, true), alone = failure(b, false);
      EXPECT_NE(in_batch.find("overlap explosion at step"), std::string::npos) << in_batch;
      EXPECT_EQ(in_batch.find("overlap explosion at step 1 "), std::string::npos) << in_batch;
      EXPECT_EQ(in_batch, alone);
      EXPECT_EQ(a.step_count(), b.step_count());
      EXPECT_EQ(0, std::memcmp(a.particles().position.data(), b.particles().position.data(),
                               a.particles().size() * sizeof(engine::Vec3)));
    }
  }
}

}  // namespace
}  // namespace densa
