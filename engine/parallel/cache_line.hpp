// A value on cache lines of its own, for per-thread slots kept side by side. Threads that each
// write their own slot (a vector's end pointer at every push or resize) would otherwise take the
// shared line from each other at every write: false sharing, about 250 ns a transfer between
// this project's two vCPUs. The neighbour search's per-thread partner lists on lines of their
// own make the 2-thread pair-list build at N = 10^4 1.85 times as fast as 1 thread, against
// 1.37 with their 24-byte headers sharing a line (densa_microbench
// --benchmark_filter=BM_PairListBuild/10000/56 with OMP_NUM_THREADS=1 and 2; docs/performance.md,
// "The neighbour list").
#pragma once

#include <cstddef>

namespace densa::engine {

inline constexpr std::size_t kCacheLineBytes = 64;

template <class T>
struct alignas(kCacheLineBytes) OnItsOwnLines {
  T value;
};

}  // namespace densa::engine
