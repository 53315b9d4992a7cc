// Software prefetch for the force pass's irregular reads (docs/performance.md, "What makes it
// fast"). Hints only: they change when data arrives, never what is computed, so results are
// the same bits with or without them. Below the sizes where they pay (data in L2 or a warm L3)
// they only cost instructions, so the force pass asks for them by size (force_compute.cpp).
//
// Every prefetch goes through prefetch_line / prefetch_for_write, an `asm volatile` on x86. GCC
// treats __builtin_prefetch as free of side effects, so a helper made only of them can be
// judged `const` and a call to it that was not inlined early deleted as dead code, and the
// batched pair loop then has no prefetch at all. tests/engine/parallel/prefetch_emitted_test.sh
// checks the object code.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/force_pass/pair_forces.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

// run.prefetch: by size (the thresholds measured in docs/performance.md), always, or never.
enum class PrefetchMode { automatic, on, off };

// "auto", "on" or "off"; anything else is an InputError naming run.prefetch.
PrefetchMode prefetch_mode_from(const std::string& name);
const char* prefetch_mode_name(PrefetchMode mode);

// This core's L2 in bytes (1 MiB when the system does not say).
inline std::size_t l2_cache_bytes() {
  static const std::size_t bytes = [] {
    const long size = sysconf(_SC_LEVEL2_CACHE_SIZE);
    return size > 0 ? static_cast<std::size_t>(size) : std::size_t{1} << 20;
  }();
  return bytes;
}

// Asks for the cache line at p, to read it, into every level of the cache.
__attribute__((always_inline)) inline void prefetch_line(const void* p) {
#if defined(__x86_64__)
  asm volatile("prefetcht0 %0" ::"m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p);
#endif
}

// Asks for the cache line at p in order to write it: taken from another core's cache early,
// so that the store that follows does not wait for it (x86 PREFETCHW, a hint that changes
// nothing on processors without it; elsewhere a prefetch for writing).
__attribute__((always_inline)) inline void prefetch_for_write(const void* p) {
#if defined(__x86_64__)
  asm volatile("prefetchw %0" ::"m"(*static_cast<const char*>(p)));
#else
  __builtin_prefetch(p, 1);
#endif
}

// Both cache lines of a 48-byte PairSum (two of three straddle a line), to read or to write.
__attribute__((always_inline)) inline void prefetch_sum(const PairSum* sum) {
  const char* at = reinterpret_cast<const char*>(sum);
  prefetch_line(at);
  prefetch_line(at + sizeof(PairSum) - 1);
}
__attribute__((always_inline)) inline void prefetch_sum_for_write(const PairSum* sum) {
  const char* at = reinterpret_cast<const char*>(sum);
  prefetch_for_write(at);
  prefetch_for_write(at + sizeof(PairSum) - 1);
}

// The lines of partner j that the force stage of the pair's own batch reads (velocity, spin)
// and adds to (its sum, when not null: both lines), asked for at the batch's first stage, so
// that the batch's square roots, divisions and logarithms overlap the wait: 1.12-1.15 times the
// 1-thread speed of a build without it at N = 10^5-10^6 (bench/compare_builds.sh;
// docs/performance.md, "Memory"); prefetch_partner's lines 64 pairs ahead as well are no faster
// ("Measured and not kept"). Read prefetches: x86-64-v2 code has no PREFETCHW, and one in the
// far segments' loop measures no different.
__attribute__((always_inline)) inline void prefetch_partner_motion(std::uint32_t j,
                                                                   const Vec3* velocity,
                                                                   const Vec3* omega,
                                                                   const PairSum* sums) {
  prefetch_line(&velocity[j]);
  prefetch_line(&omega[j]);
  if (sums) prefetch_sum(&sums[j]);
}

// The pair loop's gathers of the second particle j of pair k: position and type, and the lines
// above. Its partners come from the neighbouring cells, far apart in memory once the state is
// larger than L2, and the hardware prefetcher does not follow them.
__attribute__((always_inline)) inline void prefetch_partner(const std::uint32_t* second,
                                                            std::size_t k, const Vec3* position,
                                                            const Vec3* velocity, const Vec3* omega,
                                                            const std::int32_t* type,
                                                            const PairSum* sums) {
  const std::uint32_t j = second[k];
  prefetch_line(&position[j]);
  prefetch_line(&type[j]);
  prefetch_partner_motion(j, velocity, omega, sums);
}

// The lines of particle i that the per-particle pass of a team writes and the other thread may
// hold: its velocity and spin (read there as a partner in the pair pass) and both lines of its
// sum (added to there when i's first pairs are that thread's), asked for in order to write.
__attribute__((always_inline)) inline void prefetch_shared_lines(std::size_t i,
                                                                 const Vec3* velocity,
                                                                 const Vec3* omega,
                                                                 const PairSum* sums) {
  prefetch_for_write(&velocity[i]);
  prefetch_for_write(&omega[i]);
  prefetch_sum_for_write(&sums[i]);
}

// The lines of particle i that the per-particle pass reads in order beyond the pair sums' own
// stream: its sum (both lines), velocity, spin and position, and its run-and-tumble clock when
// the activity is on (whether or not i is active: a test of i's flag here is a branch that
// mispredicts, and it made the pass slower, not faster). They are read in store order, yet
// once they are beyond L2 the hardware prefetcher leaves their loads waiting: a dozen streams,
// the clocks read for the active 30 % of the particles only, the sums just written by the pair
// pass (without these hints, perf annotate at N = 10^5 puts the pass's hottest loads on the
// clock's phase and the sum; asked for 8 particles ahead, the pass takes 0.83-0.93 of its time
// at 10^5-10^6 on 1 and 2 threads, 4 or 16 ahead 1.02-1.09 times as long as 8 ahead:
// docs/performance.md, "Memory").
__attribute__((always_inline)) inline void prefetch_particle_lines(
    std::size_t i, const PairSum* sums, const Vec3* velocity, const Vec3* omega,
    const Vec3* position, const void* tumble_clock) {
  prefetch_sum(&sums[i]);
  prefetch_line(&velocity[i]);
  prefetch_line(&omega[i]);
  prefetch_line(&position[i]);
  if (tumble_clock) prefetch_line(tumble_clock);
}

// The per-particle pass's reads of the pair records in incidence entries [from, to): both cache
// lines of each 48-byte record (two of three records straddle a line). The records of the pairs
// where i is second were written one x-layer of cells earlier, megabytes back at N >= 10^5.
__attribute__((always_inline)) inline void prefetch_pair_records(std::uint32_t from,
                                                                 std::uint32_t to,
                                                                 const std::uint32_t* incident,
                                                                 const PairSum* sum) {
  for (std::uint32_t e = from; e < to; ++e) prefetch_sum(&sum[incident[e] >> 1]);
}

}  // namespace densa::engine
