// Stage 2 of the batched pair loop (engine/pair_pass.cpp): for each pair of a batch, the centre
// distance d = |r_ij|, 1/d and the lubrication resistances X_A, Y_A (docs/model.md, "Forces"),
// without a branch on where the pair's gap lies.
//
// Why without a branch: whether a pair is in range, in the gap or at the floor h_min a' changes
// from pair to pair with no pattern a predictor can learn, except by remembering the whole list.
// At N = 10^3 it does remember it from one step to the next (about 5000 pairs); from N ~ 10^4 on
// it cannot, and without these branches the pair pass takes 0.78 of its time there (at
// N = 10^4-10^5; densa_microbench --benchmark_filter='BM_Step/full/1000/56|TenSystems' shows
// what the remaining branches cost; docs/performance.md, "The pair pass"). Two pairs at a time
// with SSE2 masks, the same operations as lubrication_regime() on each lane
// (h = d - (a_i + a_j); X_A = (X_A h) / h in the gap, X_A(h_min a') and Y_A(h_min a') at the
// floor), so the same bits.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "engine/pair_kernels.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#define DENSA_BATCH_RESISTANCES_SSE2 1
#endif

namespace densa::engine {

// The batch's m pairs: squared distances d2[q] and size classes cls[q] (index into table).
// For each pair in range (d2 < reach2): d[q], inv_d[q], X_A in xa[q], and, at the floor, Y_A in
// ya[q]; lub_on[q] when lubrication acts (gap or floor). A pair in the gap lists the argument
// a'/h of its logarithm in log_arg and its index q in log_of; Y_A = shear_prefactor ln(a'/h)
// is left to the caller (log_batch). Returns the number of logarithms. For a pair out of range
// xa = ya = 0 and lub_on = false; d and inv_d are then unspecified.
// Room: every array for m rounded up to even; when m is odd, d2[m] and cls[m] are written (the
// padding lane is out of range) and log_arg, log_of have room for one more.
inline std::size_t batch_resistances(const PairConstants* table, double* d2, int* cls,
                                     std::size_t m, double* d, double* inv_d, double* xa,
                                     double* ya, bool* lub_on, double* log_arg,
                                     std::uint32_t* log_of) {
  std::size_t n_log = 0;
#ifdef DENSA_BATCH_RESISTANCES_SSE2
  if (m & 1U) {
    d2[m] = std::numeric_limits<double>::infinity();
    cls[m] = 0;
  }
  const __m128d one = _mm_set1_pd(1.0);
  for (std::size_t q = 0; q < m; q += 2) {
    const PairConstants& c0 = table[cls[q]];
    const PairConstants& c1 = table[cls[q + 1]];
    const __m128d d2v = _mm_loadu_pd(d2 + q);
    const __m128d in = _mm_cmplt_pd(d2v, _mm_set_pd(c1.reach2, c0.reach2));
    const __m128d dv = _mm_sqrt_pd(d2v);
    _mm_storeu_pd(d + q, dv);
    _mm_storeu_pd(inv_d + q, _mm_div_pd(one, dv));
    // h = d - (a_i + a_j); gap: h_min a' < h <= h_cut a'; floor: h <= h_min a'
    const __m128d h = _mm_sub_pd(dv, _mm_set_pd(c1.radius_sum, c0.radius_sum));
    const __m128d floor = _mm_set_pd(c1.lub_gap_floor, c0.lub_gap_floor);
    const __m128d cut = _mm_set_pd(c1.lub_gap_cut, c0.lub_gap_cut);
    const __m128d gap = _mm_and_pd(in, _mm_and_pd(_mm_cmple_pd(h, cut), _mm_cmpgt_pd(h, floor)));
    const __m128d at_floor = _mm_and_pd(in, _mm_cmple_pd(h, floor));
    // 1/h in the gap (1 elsewhere, so that no lane divides by zero)
    const __m128d h_or_one = _mm_or_pd(_mm_and_pd(gap, h), _mm_andnot_pd(gap, one));
    const __m128d inv_h = _mm_div_pd(one, h_or_one);
    // X_A = (X_A h) / h in the gap, X_A(h_min a') at the floor; Y_A(h_min a') at the floor
    const __m128d xa_gap =
        _mm_mul_pd(_mm_set_pd(c1.squeeze_prefactor, c0.squeeze_prefactor), inv_h);
    const __m128d xa_floor = _mm_set_pd(c1.squeeze_at_floor, c0.squeeze_at_floor);
    _mm_storeu_pd(xa + q, _mm_or_pd(_mm_and_pd(gap, xa_gap), _mm_and_pd(at_floor, xa_floor)));
    _mm_storeu_pd(ya + q, _mm_and_pd(at_floor, _mm_set_pd(c1.shear_at_floor, c0.shear_at_floor)));
    const int gap_bits = _mm_movemask_pd(gap);
    const int on_bits = gap_bits | _mm_movemask_pd(at_floor);
    lub_on[q] = (on_bits & 1) != 0;
    lub_on[q + 1] = (on_bits & 2) != 0;
    // Both lanes' log arguments are stored; only a lane in the gap advances the count.
    const __m128d arg = _mm_mul_pd(_mm_set_pd(c1.a_min, c0.a_min), inv_h);
    log_arg[n_log] = _mm_cvtsd_f64(arg);
    log_of[n_log] = static_cast<std::uint32_t>(q);
    n_log += static_cast<std::size_t>(gap_bits & 1);
    log_arg[n_log] = _mm_cvtsd_f64(_mm_unpackhi_pd(arg, arg));
    log_of[n_log] = static_cast<std::uint32_t>(q + 1);
    n_log += static_cast<std::size_t>((gap_bits >> 1) & 1);
  }
#else
  for (std::size_t q = 0; q < m; ++q) {
    const PairConstants& c = table[cls[q]];
    lub_on[q] = false;
    d[q] = inv_d[q] = xa[q] = ya[q] = 0.0;
    if (!(d2[q] < c.reach2)) continue;
    d[q] = std::sqrt(d2[q]);
    inv_d[q] = 1.0 / d[q];
    const LubricationRegime regime =
        lubrication_regime(c, d[q] - c.radius_sum, xa[q], ya[q], log_arg[n_log]);
    lub_on[q] = regime != LubricationRegime::none;
    log_of[n_log] = static_cast<std::uint32_t>(q);
    n_log += regime == LubricationRegime::gap ? 1 : 0;
  }
#endif
  return n_log;
}

}  // namespace densa::engine
