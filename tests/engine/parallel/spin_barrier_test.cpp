// SpinBarrier (engine/parallel/spin_barrier.hpp), the step's barrier between the drift, the pair
// pass and the particle pass: no thread leaves before all arrived, and what each wrote before is
// what the others read after, round after round, spinning or asleep; a team of one passes and
// leaves it at rest; a copy starts at rest.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "engine/parallel/spin_barrier.hpp"

namespace densa {
namespace {

// Rounds of: write my slot, barrier, read every slot, barrier.
int wrong_reads(engine::SpinBarrier& barrier, int team_size, int rounds) {
  std::vector<long> slot(static_cast<std::size_t>(team_size), -1);
  int wrong = 0;
#pragma omp parallel num_threads(team_size) reduction(+ : wrong)
  {
    const int me = omp_get_thread_num();
    const int team = omp_get_num_threads();
    for (int round = 0; round < rounds; ++round) {
      slot[static_cast<std::size_t>(me)] = round * team + me;
      barrier.wait(team);
      for (int t = 0; t < team; ++t)
        if (slot[static_cast<std::size_t>(t)] != round * team + t) ++wrong;
      barrier.wait(team);  // nobody writes the next round before all have read this one
    }
  }
  return wrong;
}

int wrong_reads(int team_size, int rounds) {
  engine::SpinBarrier barrier;
  return wrong_reads(barrier, team_size, rounds);
}

TEST(SpinBarrier, EveryThreadSeesWhatEveryOtherWroteBeforeIt) {
  EXPECT_EQ(wrong_reads(2, 5000), 0);
  // More threads than this machine's cores: the waiters sleep after a short spin.
  EXPECT_EQ(wrong_reads(3, 100), 0);
}

// A partner that arrives late (2 ms, longer than the spinning) finds the other asleep in the
// kernel and must wake it; its writes are still seen. (A lost wake-up hangs here.)
TEST(SpinBarrier, ALateThreadWakesTheOneThatWentToSleep) {
  engine::SpinBarrier barrier;
  std::vector<long> slot(2, -1);
  int wrong = 0;
#pragma omp parallel num_threads(2) reduction(+ : wrong)
  {
    const int me = omp_get_thread_num();
    const int team = omp_get_num_threads();
    for (int round = 0; round < 5; ++round) {
      if (me == round % team) std::this_thread::sleep_for(std::chrono::milliseconds(2));
      slot[static_cast<std::size_t>(me)] = 10 * round + me;
      barrier.wait(team);
      for (int t = 0; t < team; ++t)
        if (slot[static_cast<std::size_t>(t)] != 10 * round + t) ++wrong;
      barrier.wait(team);
    }
  }
  EXPECT_EQ(wrong, 0);
}

// The force pass's barrier serves a team of one (a step below kParallelThreshold particles) and
// then a team of two on the same object: a team of one passes at once, and leaves the barrier at
// rest. (A barrier that kept its thread counted would hang a team of one at its second wait,
// which ctest reports at its timeout, and would let the first thread of the team of two through
// before the other arrived: its reads of the other's slot would be wrong.)
TEST(SpinBarrier, ATeamOfOnePassesAndLeavesTheBarrierAtRestForATeamOfTwo) {
  engine::SpinBarrier barrier;
  int passed = 0;
  for (int round = 0; round < 3; ++round) {
    barrier.wait(1);
    ++passed;
  }
  EXPECT_EQ(passed, 3);
  EXPECT_EQ(wrong_reads(barrier, 2, 200), 0);
  barrier.wait(1);
  EXPECT_EQ(wrong_reads(barrier, 2, 200), 0);
}

// ForceCompute is copied and assigned with its barrier: the copy starts at rest, even when the
// original has a thread waiting in it. Here thread 1 of a team of two has called the original's
// wait and waits for thread 0, which meanwhile copies and assigns the barrier and passes each
// copy as a team of one, then joins thread 1; the copies then serve a team of two.
TEST(SpinBarrier, ACopyOfABarrierInUseStartsAtRest) {
  engine::SpinBarrier original;
  engine::SpinBarrier copied;
  engine::SpinBarrier assigned;
  std::atomic<bool> waiting{false};
  int passed = 0;
#pragma omp parallel num_threads(2)
  {
    if (omp_get_thread_num() == 1) {
      waiting.store(true);
      original.wait(2);
    } else if (omp_get_num_threads() == 2) {
      while (!waiting.load()) {
      }
      engine::SpinBarrier copy = original;
      copy.wait(1);
      assigned = original;
      assigned.wait(1);
      copied = copy;
      passed = 2;
      original.wait(2);
    }
  }
  ASSERT_EQ(passed, 2);
  EXPECT_EQ(wrong_reads(copied, 2, 200), 0);
  EXPECT_EQ(wrong_reads(assigned, 2, 200), 0);
  EXPECT_EQ(wrong_reads(original, 2, 200), 0);
}

}  // namespace
}  // namespace densa
