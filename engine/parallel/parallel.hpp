// When the step loop opens a parallel region. Loops over fewer items than kParallelThreshold
// run serially: a parallel region costs microseconds, more than the work of a few hundred
// particles, and an oversubscribed machine makes it worse. Results do not depend on it (every
// parallel loop is order-independent by construction).
#pragma once

#include <omp.h>

#include <cstddef>

namespace densa::engine {

inline constexpr std::size_t kParallelThreshold = 256;

// Whether a per-step loop over `items` opens a parallel region at all. With a team of one it
// does not: a region that runs on one thread (even `if (false)`) still ends in a futex system
// call in libgomp, and so does each barrier in it. Where system calls are slow (this project's
// VM: 1.2 us each in a loop, more in a run, 3 per step) skipping them makes a 1-thread step at
// N = 10^3 1.1-1.2 times faster (bench/compare_builds.sh; strace -c -f densa bench full
// --threads 1 counts the calls, none per step; docs/performance.md, "Two threads"). The code
// that skips the region runs the same body, whose orphaned `omp master` then runs on the one
// thread: the same bits.
inline bool opens_team(std::size_t items) {
  return items >= kParallelThreshold && omp_get_max_threads() > 1;
}

}  // namespace densa::engine
