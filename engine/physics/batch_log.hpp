// Natural logarithms of a batch of doubles, two at a time: the lubrication resistances of a
// batch of pairs need one each (docs/model.md, "Forces"), and the scalar log was 13 % of a step at
// N = 10^3 (docs/performance.md). On x86-64 with glibc this calls libmvec's 2-lane log
// (_ZGVbN2v_log of the x86-64 vector function ABI, SSE4, max error 4 ulp per the glibc
// manual; the result does not depend on the thread count); elsewhere std::log. log_as_batch is
// the same logarithm of one value, so that the one-pair kernels (engine/physics/pair_kernels.hpp)
// give the bits of the batched ones (engine/physics/pair_kernels_batch.hpp).
#pragma once

#include <cmath>
#include <cstddef>

#if defined(__x86_64__) && defined(__GLIBC__)
#include <emmintrin.h>
extern "C" __m128d _ZGVbN2v_log(__m128d);  // NOLINT: glibc's libmvec
#define DENSA_HAVE_LIBMVEC 1
#endif

namespace densa::engine {

// y[s] = ln(x[s]) for s < n. x must have room for n rounded up to even (x[n] is written when n
// is odd), y likewise.
inline void log_batch(double* x, double* y, std::size_t n) {
#ifdef DENSA_HAVE_LIBMVEC
  if (n & 1U) x[n] = 1.0;
  for (std::size_t s = 0; s < n; s += 2) _mm_storeu_pd(y + s, _ZGVbN2v_log(_mm_loadu_pd(x + s)));
#else
  for (std::size_t s = 0; s < n; ++s) y[s] = std::log(x[s]);
#endif
}

// ln(x) as log_batch gives it (each lane is computed on its own, whatever the other holds:
// BatchLog.OneValueIsEitherLaneOfTheBatch).
inline double log_as_batch(double x) {
#ifdef DENSA_HAVE_LIBMVEC
  return _mm_cvtsd_f64(_ZGVbN2v_log(_mm_set_pd(1.0, x)));
#else
  return std::log(x);
#endif
}

}  // namespace densa::engine
