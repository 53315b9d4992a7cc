// Loops over fewer items than this run serially: a parallel region costs microseconds, more
// than the work of a few hundred particles, and an oversubscribed machine makes it worse.
// Results do not depend on it (every parallel loop is order-independent by construction).
#pragma once

#include <cstddef>

namespace densa::engine {
inline constexpr std::size_t kParallelThreshold = 256;
}
