// A force evaluation that goes wrong stops the step with a diagnostic that says where: a
// non-finite force names a particle (or its pair), with or without the per-pair detail (without
// it the pairs keep no records, engine/pair_forces.hpp).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <string>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"

namespace densa {
namespace {

TEST(HealthCheck, NonFiniteForceNamesTheParticleWithOrWithoutDetail) {
  for (bool detail : {true, false}) {
    omp_set_num_threads(2);
    engine::Parameters p;
    p.system.n = 300;
    p.system.phi = 0.5;
    engine::Simulation sim(p);
    sim.set_pair_detail(detail);
    sim.run_steps(3);
    const std::size_t k = 17;
    sim.particles().external_force[k].y = std::numeric_limits<double>::quiet_NaN();
    const std::string id = std::to_string(sim.particles().id[k]);
    try {
      sim.step();
      ADD_FAILURE() << "a NaN force went through, detail " << detail;
    } catch (const PhysicsError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("non-finite force at step 4"), std::string::npos) << what;
      const std::string where = detail ? "worst pair: particles " : "on particle " + id + " at (";
      EXPECT_NE(what.find(where), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace densa
