// SpinBarrier (engine/spin_barrier.hpp), the step's barrier between the drift, the pair pass and
// the particle pass: no thread leaves before all arrived, and what each wrote before is what the
// others read after, round after round, spinning or asleep; and a team of one passes.
#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <thread>
#include <vector>

#include "engine/spin_barrier.hpp"

namespace densa {
namespace {

// Rounds of: write my slot, barrier, read every slot, barrier.
int wrong_reads(int team_size, int rounds) {
  engine::SpinBarrier barrier;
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

TEST(SpinBarrier, ATeamOfOnePassesAndACopyStartsAtRest) {
  engine::SpinBarrier barrier;
  for (int round = 0; round < 3; ++round) barrier.wait(1);
  engine::SpinBarrier copy = barrier;
  copy.wait(1);
  SUCCEED();
}

}  // namespace
}  // namespace densa
