// A barrier for the threads of one parallel region that waits by spinning, never in the
// kernel. libgomp's barrier ends with a futex system call by the last thread to arrive (to wake
// sleepers, whether or not any sleep), and where system calls are slow, as in this project's
// VM, that call sat on the critical path of every step (docs/performance.md, twelfth session).
// A thread that has spun for long (a descheduled partner: more threads than free cores) yields
// its core between checks.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>

namespace densa::engine {

class SpinBarrier {
 public:
  SpinBarrier() = default;
  // Copying gives a barrier at rest: a barrier is in use only inside a parallel region, never
  // while its owner is copied or assigned.
  SpinBarrier(const SpinBarrier&) {}
  SpinBarrier& operator=(const SpinBarrier&) { return *this; }

  // Returns when all `team` threads of the calling region have called wait(). Everything a
  // thread wrote before its call is visible to every thread after theirs (release / acquire).
  void wait(int team) {
    const std::uint32_t generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == team) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(generation + 1, std::memory_order_release);
      return;
    }
    for (std::uint32_t spins = 0; generation_.load(std::memory_order_acquire) == generation;) {
      if (spins < kSpinsBeforeYield) {
        ++spins;
        pause();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  // About a millisecond of spinning on a few-GHz core.
  static constexpr std::uint32_t kSpinsBeforeYield = 1u << 16;
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
};

}  // namespace densa::engine
