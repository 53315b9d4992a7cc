// A barrier for the threads of one parallel region that waits by spinning, and sleeps in the
// kernel only when spinning has not paid. libgomp's barrier ends with a futex system call by the
// last thread to arrive (to wake sleepers, whether or not any sleep), and where system calls are
// slow, as in this project's VM, that call is on the critical path of every step (strace -c
// -f densa bench full --threads 2: 2 futex calls per step with these barriers, the region's
// fork and join; docs/performance.md, "Two threads"). This one makes the call only when a
// thread sleeps.
// A thread sleeps after about 0.3 ms of spinning, or at once when the team has more threads
// than the process has CPUs: a partner that is not running cannot arrive while we spin.
#pragma once

#include <omp.h>

#include <atomic>
#include <cstdint>

namespace densa::engine {

class SpinBarrier {
 public:
  SpinBarrier() = default;
  // Copying gives a barrier at rest: a barrier is in use only inside a parallel region, never
  // while its owner is copied or assigned.
  SpinBarrier(const SpinBarrier&) {}
  SpinBarrier& operator=(const SpinBarrier&) { return *this; }

  // Returns when all `team` threads of the calling region have called wait(). Everything a
  // thread wrote before its call is visible to every thread after theirs.
  void wait(int team) {
    const std::uint32_t generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == team) {
      arrived_.store(0, std::memory_order_relaxed);
      // seq_cst with the sleepers' count below: either we see a sleeper and wake it, or the
      // sleeper sees the new generation before it sleeps.
      generation_.store(generation + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) generation_.notify_all();
      return;
    }
    const std::uint32_t spins = team > processors() ? kSpinsOversubscribed : kSpins;
    for (std::uint32_t s = 0; s < spins; ++s) {
      if (generation_.load(std::memory_order_acquire) != generation) return;
      pause();
    }
    sleepers_.fetch_add(1, std::memory_order_seq_cst);
    while (generation_.load(std::memory_order_seq_cst) == generation)
      generation_.wait(generation, std::memory_order_seq_cst);
    sleepers_.fetch_sub(1, std::memory_order_relaxed);
  }

 private:
  static constexpr std::uint32_t kSpins = 1u << 14;          // ~0.3 ms of x86 PAUSE
  static constexpr std::uint32_t kSpinsOversubscribed = 64;  // a few hundred ns
  static int processors() {
    static const int count = omp_get_num_procs();
    return count;
  }
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  std::atomic<int> sleepers_{0};
};

}  // namespace densa::engine
