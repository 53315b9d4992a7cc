// A value on cache lines of its own, for per-thread slots kept side by side. Threads that each
// write their own slot (a vector's end pointer at every push or resize) would otherwise take the
// shared line from each other at every write: false sharing, about 250 ns a transfer between
// this project's two vCPUs (docs/performance.md, twenty-third session: the neighbour search's
// per-thread partner lists, whose 24-byte headers shared a line, made the 2-thread pair-list
// build at N = 10^4 1.37 times as fast as 1 thread; on lines of their own, 1.85 times).
#pragma once

#include <cstddef>

namespace densa::engine {

inline constexpr std::size_t kCacheLineBytes = 64;

template <class T>
struct alignas(kCacheLineBytes) OnItsOwnLines {
  T value;
};

}  // namespace densa::engine
