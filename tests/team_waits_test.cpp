// The force pass's record of what its threads spent waiting for one another (engine::TeamWaits,
// ForceCompute::team_waits): nothing with one thread; with two threads and a lopsided split of
// the pair list, the thread with the small share waits at the barrier after the pair pass for
// most of that pass.
#include <gtest/gtest.h>
#include <omp.h>

#include "engine/simulation.hpp"

namespace densa {
namespace {

engine::Parameters system_of(std::int64_t n) {
  engine::Parameters p;
  p.system.n = n;
  p.system.phi = 0.55;
  p.active.fraction = 0.3;
  p.active.force = 1.0;
  return p;
}

TEST(TeamWaits, NoneWithOneThread) {
  omp_set_num_threads(1);
  engine::Simulation sim(system_of(2000));
  sim.run_steps(10);
  const engine::TeamWaits& w = sim.forces().team_waits();
  EXPECT_EQ(w.team_seconds, 0.0);
  EXPECT_EQ(w.total(), 0.0);
  EXPECT_EQ(w.share(), 0.0);
}

TEST(TeamWaits, TheThreadWithTheSmallShareWaitsAfterThePairPass) {
  omp_set_num_threads(2);
  engine::Simulation sim(system_of(2000));
  const engine::TeamWaits before = sim.forces().team_waits();
  const double pair_before = sim.timers().pair;
  // 95 % of the pairs for thread 0, 5 % for thread 1, for fewer evaluations than the first
  // rebalance takes (20): thread 1 waits about 0.9 of every pair pass.
  sim.set_pair_shares({0.95, 0.05});
  sim.run_steps(15);
  ASSERT_EQ(sim.forces().pair_ranges().ranges(), 2u);
  const engine::TeamWaits w = sim.forces().team_waits().since(before);
  const double pair_seconds = sim.timers().pair - pair_before;
  ASSERT_GT(pair_seconds, 0.0);
  EXPECT_GT(w.after_pairs, 0.5 * pair_seconds)
      << "after the pair pass " << w.after_pairs << " s of a " << pair_seconds << " s pass";
  // Two threads' time in the regions, and the waits inside it.
  EXPECT_GT(w.team_seconds, 2.0 * pair_seconds * 0.99);
  EXPECT_GE(w.after_opening, 0.0);
  EXPECT_GE(w.at_end, 0.0);
  EXPECT_LE(w.total(), w.team_seconds);
  EXPECT_GT(w.share(), 0.0);
  EXPECT_LT(w.share(), 1.0);
}

}  // namespace
}  // namespace densa
