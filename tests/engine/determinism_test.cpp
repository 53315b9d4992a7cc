// Results do not depend on the number of threads: the same seed gives bitwise the same run
// with 1 and 2 threads (ARCHITECTURE.md, "Determinism": per-pair arrays, fixed-order per-particle
// sums, counter RNG).
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

#include <stdexcept>

#include "engine/errors.hpp"
#include "engine/observables/stress.hpp"
#include "engine/observables/thermo.hpp"
#include "engine/simulation.hpp"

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

// detail: every step records the per-pair detail, so its pair forces go through per-pair
// records; without it they are added straight into per-particle sums, except for the particles
// that two threads share (engine/parallel/pair_ranges.hpp). Both must give the same bits.
State run(int threads, int steps, bool detail = true, std::vector<double> shares = {}) {
  omp_set_num_threads(threads);
  engine::Simulation sim(small_active_system());
  sim.set_pair_detail(detail);
  if (!shares.empty()) sim.set_pair_shares(shares);
  sim.run_steps(steps);
  sim.set_pair_detail(true);
  sim.step();
  State s{sim.particles().position, sim.particles().velocity, sim.particles().omega,
          engine::compute_thermo(sim).eta_r};
  return s;
}

bool bitwise_equal(const std::vector<engine::Vec3>& a, const std::vector<engine::Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
}

TEST(Determinism, OneAndTwoThreadsGiveBitwiseIdenticalTrajectories) {
  const State one = run(1, 1500);
  for (const auto& [threads, detail] : {std::pair{2, true}, {1, false}, {2, false}, {3, false}}) {
    const State other = run(threads, 1500, detail);
    EXPECT_TRUE(bitwise_equal(one.position, other.position)) << threads << detail;
    EXPECT_TRUE(bitwise_equal(one.velocity, other.velocity)) << threads << detail;
    EXPECT_TRUE(bitwise_equal(one.omega, other.omega)) << threads << detail;
    EXPECT_EQ(one.eta_r, other.eta_r) << threads << detail;
  }
}

// Two copies of the same run without the pair detail (made on the current thread count), for a
// batch of steps and for one step at a time; the store sorted every `sort_every` rebuilds, which
// come every few tens of steps (a small skin).
struct BatchAndSingle {
  static engine::Parameters params(int sort_every) {
    engine::Parameters p = small_active_system();
    p.run.sort_every = sort_every;
    p.run.skin = 0.01;
    return p;
  }
  explicit BatchAndSingle(int sort_every) : batch(params(sort_every)), single(params(sort_every)) {
    batch.set_pair_detail(false);
    single.set_pair_detail(false);
  }
  engine::Simulation batch, single;
};

// A batch of steps (Simulation::run_steps) takes each step's opening half kick and drift in the
// step before's particle pass (engine/physics/drift_kernel.hpp): the same bits as one step at a
// time, through neighbour rebuilds and spatial sorts inside the batch, with 1 and 2 threads, and
// the last step's pair detail as asked.
TEST(Determinism, ABatchOfStepsIsTheSameAsStepByStep) {
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    // a spatial sort every second rebuild: the store moves inside the batch
    BatchAndSingle runs(2);
    engine::Simulation &batch = runs.batch, &single = runs.single;
    const auto builds = batch.neighbor_builds();
    batch.run_steps(1200, true);
    for (int k = 0; k < 1200; ++k) {
      if (k == 1199) single.set_pair_detail(true);
      single.step();
    }
    EXPECT_GT(batch.neighbor_builds() - builds, 4) << "rebuilds inside the batch";
    EXPECT_EQ(batch.neighbor_builds(), single.neighbor_builds());
    EXPECT_EQ(batch.step_count(), single.step_count());
    const auto& a = batch.particles();
    const auto& b = single.particles();
    EXPECT_TRUE(bitwise_equal(a.position, b.position)) << threads;
    EXPECT_TRUE(bitwise_equal(a.velocity, b.velocity)) << threads;
    EXPECT_TRUE(bitwise_equal(a.omega, b.omega)) << threads;
    EXPECT_TRUE(bitwise_equal(a.force, b.force)) << threads;
    EXPECT_TRUE(bitwise_equal(a.displacement, b.displacement)) << threads;
    // The last step recorded the detail in both; the stress reads it.
    ASSERT_TRUE(batch.forces().pair_forces().detail);
    EXPECT_EQ(engine::compute_thermo(batch).eta_r, engine::compute_thermo(single).eta_r);
    // And the steps after a batch go on from a whole step.
    batch.step();
    single.step();
    EXPECT_TRUE(bitwise_equal(a.position, b.position)) << threads;
  }
}

// Batches of every length from 1 up, as the run loop takes them between observed steps: the
// first step of a batch takes its own drift and opens the next, so the neighbour rebuilds fall
// on every place in a batch, the second one included (where the next step's drift results are
// in the threads' slots while the first step's pass ends).
TEST(Determinism, ShortBatchesOfStepsAreTheSameAsStepByStep) {
  const int lengths[] = {2, 3, 2, 5, 7, 1, 2, 4};
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    BatchAndSingle runs(3);
    engine::Simulation &batch = runs.batch, &single = runs.single;
    const auto builds = single.neighbor_builds();
    for (int b = 0; b < 240; ++b) {
      const int n = lengths[b % 8];
      batch.run_steps(n, false);
      for (int k = 0; k < n; ++k) single.step();
      ASSERT_TRUE(bitwise_equal(batch.particles().position, single.particles().position))
          << threads << " threads, batch " << b << " of " << n << " steps";
      ASSERT_TRUE(bitwise_equal(batch.particles().velocity, single.particles().velocity));
      ASSERT_EQ(batch.neighbor_builds(), single.neighbor_builds()) << b;
    }
    EXPECT_GT(single.neighbor_builds() - builds, 10) << "rebuilds all through the batches";
  }
}

// The threads' shares of the pair list move with their measured speeds
// (engine/parallel/pair_ranges.hpp): a run started from lopsided shares, and rebalanced as it goes,
// is still the same to the bit.
TEST(Determinism, ThePairSplitBetweenThreadsDoesNotChangeTheRun) {
  const State one = run(1, 1000, false);
  for (const std::vector<double>& shares :
       {std::vector<double>{0.8, 0.2}, std::vector<double>{0.1, 0.9}}) {
    const State two = run(2, 1000, false, shares);
    EXPECT_TRUE(bitwise_equal(one.position, two.position)) << shares[0];
    EXPECT_TRUE(bitwise_equal(one.velocity, two.velocity)) << shares[0];
    EXPECT_TRUE(bitwise_equal(one.omega, two.omega)) << shares[0];
    EXPECT_EQ(one.eta_r, two.eta_r);
  }
  // The shares are the ones asked for until the first rebalance (when a balance window closes,
  // at the end of an evaluation; it takes effect at the next one).
  omp_set_num_threads(2);
  engine::Simulation sim(small_active_system());
  sim.set_pair_shares({0.8, 0.2});
  sim.step();
  const auto& ranges = sim.forces().pair_ranges();
  ASSERT_EQ(ranges.ranges(), 2u);
  EXPECT_NEAR(static_cast<double>(ranges.end(0)), 0.8 * static_cast<double>(sim.pairs().size()),
              1.0);
  EXPECT_GT(ranges.cut_particles(), 0u);
}

// Fewer threads than ranges (a force pass called inside another parallel region, whose nested
// team has one thread): that thread takes every range in turn; the same run to the bit.
TEST(Determinism, AThreadThatTakesSeveralRangesGivesTheSameRun) {
  const State one = run(1, 300, false);
  omp_set_num_threads(2);
  engine::Simulation sim(small_active_system());
  sim.set_pair_detail(false);
  std::size_t ranges = 0;
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);  // the nested regions get one thread
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      sim.run_steps(300);
      ranges = sim.forces().pair_ranges().ranges();
      sim.set_pair_detail(true);  // as run() ends
      sim.step();
    }
  }
  omp_set_max_active_levels(levels);
  EXPECT_EQ(ranges, 2u);
  EXPECT_TRUE(bitwise_equal(one.position, sim.particles().position));
  EXPECT_TRUE(bitwise_equal(one.velocity, sim.particles().velocity));
  EXPECT_TRUE(bitwise_equal(one.omega, sim.particles().omega));
}

// Software prefetch is a hint: forced on or off, with 1 or 2 threads, the run is the same to the
// bit, with lubrication (batched pair loop) and without (one pair at a time). At this size
// "auto" leaves it off, so "on" is what puts the prefetch paths under test (and under the
// sanitizers: they index the pair and incidence arrays ahead of the loops).
TEST(Determinism, PrefetchOnOrOffGivesTheSameRun) {
  for (bool lubrication : {true, false}) {
    auto trajectory = [lubrication](const char* prefetch, int threads) {
      omp_set_num_threads(threads);
      engine::Parameters p = small_active_system();
      p.lubrication.enabled = lubrication;
      p.run.prefetch = prefetch;
      engine::Simulation sim(p);
      EXPECT_EQ(sim.forces().prefetch().mode(), engine::prefetch_mode_from(prefetch));
      // Half the steps through the per-pair records, half through the per-particle sums.
      sim.run_steps(200);
      sim.set_pair_detail(false);
      sim.run_steps(199);
      sim.set_pair_detail(true);
      sim.run_steps(1);
      return State{sim.particles().position, sim.particles().velocity, sim.particles().omega,
                   engine::compute_thermo(sim).eta_r};
    };
    const State off = trajectory("off", 1);
    for (int threads : {1, 2}) {
      const State on = trajectory("on", threads);
      EXPECT_TRUE(bitwise_equal(off.position, on.position)) << lubrication << threads;
      EXPECT_TRUE(bitwise_equal(off.velocity, on.velocity)) << lubrication << threads;
      EXPECT_TRUE(bitwise_equal(off.omega, on.omega)) << lubrication << threads;
      EXPECT_EQ(off.eta_r, on.eta_r);
    }
  }
  engine::Parameters bad = small_active_system();
  bad.run.prefetch = "sometimes";
  EXPECT_THROW(engine::Simulation::validate(bad), InputError);
}

// The run loop records the per-pair detail only on observed steps: that must not change the
// dynamics, and the detail it does record must equal the always-on detail.
TEST(Determinism, PairDetailOnlyOnObservedStepsGivesTheSameRun) {
  omp_set_num_threads(2);
  engine::Simulation always(small_active_system());
  engine::Simulation sometimes(small_active_system());
  for (int step = 1; step <= 600; ++step) {
    always.step();
    sometimes.set_pair_detail(step % 200 == 0);
    sometimes.step();
    if (step % 200 == 0) {
      EXPECT_EQ(engine::compute_thermo(always).eta_r, engine::compute_thermo(sometimes).eta_r);
      EXPECT_TRUE(bitwise_equal(always.forces().pair_forces().hydro,
                                sometimes.forces().pair_forces().hydro));
    }
  }
  EXPECT_TRUE(bitwise_equal(always.particles().position, sometimes.particles().position));
  EXPECT_TRUE(bitwise_equal(always.particles().velocity, sometimes.particles().velocity));
  EXPECT_TRUE(bitwise_equal(always.particles().omega, sometimes.particles().omega));
  // Reading the stress of a step that did not record the detail is a programming error.
  sometimes.set_pair_detail(false);
  sometimes.step();
  EXPECT_THROW(engine::compute_stress(sometimes), std::logic_error);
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
