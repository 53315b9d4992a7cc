// Results do not depend on the number of threads: the same seed gives bitwise the same run
// with 1 and 2 threads (SPEC §4: per-pair arrays, fixed-order per-particle sums, counter RNG).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include "engine/simulation.hpp"
#include "engine/thermo.hpp"

namespace densa {
namespace {

engine::Parameters small_active_system() {
  engine::Parameters p;
  p.system.n = 300;
  p.system.phi = 0.55;
  p.shear.rate = 1e-3;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  p.active.persistence = 0.2;
  return p;
}

struct State {
  std::vector<engine::Vec3> position, velocity, omega;
  double eta_r;
};

State run(int threads, int steps) {
  omp_set_num_threads(threads);
  engine::Simulation sim(small_active_system());
  sim.run_steps(steps);
  State s{sim.particles().position, sim.particles().velocity, sim.particles().omega,
          engine::compute_thermo(sim).eta_r};
  return s;
}

bool bitwise_equal(const std::vector<engine::Vec3>& a, const std::vector<engine::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

TEST(Determinism, OneAndTwoThreadsGiveBitwiseIdenticalTrajectories) {
  const State one = run(1, 1500);
  const State two = run(2, 1500);
  EXPECT_TRUE(bitwise_equal(one.position, two.position));
  EXPECT_TRUE(bitwise_equal(one.velocity, two.velocity));
  EXPECT_TRUE(bitwise_equal(one.omega, two.omega));
  EXPECT_EQ(one.eta_r, two.eta_r);
}

TEST(Determinism, PackingIsReproducibleFromTheSeed) {
  engine::Parameters p = small_active_system();
  omp_set_num_threads(1);
  engine::Simulation a(p);
  omp_set_num_threads(2);
  engine::Simulation b(p);
  EXPECT_TRUE(bitwise_equal(a.particles().position, b.particles().position));
  p.system.seed = 2;
  engine::Simulation c(p);
  EXPECT_FALSE(bitwise_equal(a.particles().position, c.particles().position));
}

}  // namespace
}  // namespace densa
