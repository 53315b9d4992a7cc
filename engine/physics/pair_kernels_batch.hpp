// The lubrication resistances of engine/physics/pair_kernels.hpp for a batch of pairs at once: the
// batched pair loop's stage 2 (engine/force_pass/pair_pass.cpp). The formulas are those of the
// one-pair kernels, its twins in pair_kernels.hpp (docs/model.md, "Forces"):
//   lubrication_regime         <-> batch_lubrication_regimes (d, 1/d, X_A, Y_A at the floor,
//                                  which pairs need a logarithm)
//   shear_resistance_from_log  <-> batch_shear_in_gap (Y_A = shear_prefactor ln(a'/h) in the
//                                  gap, its logarithms two at a time by log_batch)
//   lubrication_resistances    <-> batch_lubrication_resistances (both)
// with the same operations in the same order on each lane, so the same bits:
// tests/engine/physics/pair_kernels_batch_test.cpp pins every output of a batch to the one-pair
// kernels' over the whole range of gaps (beyond h_cut a', in the gap, at and below the floor
// h_min a', in an overlap), both size classes and every batch length. A change of a formula
// changes both.
//
// Why a batch without a branch: whether a pair is in range, in the gap or at the floor changes
// from pair to pair with no pattern a predictor can learn, except by remembering the whole list.
// At N = 10^3 it does remember it from one step to the next (about 5000 pairs); from N ~ 10^4 on
// it cannot, and without these branches the pair pass takes 0.78 of its time there (at
// N = 10^4-10^5; densa_microbench --benchmark_filter='BM_Step/full/1000/56|TenSystems' shows
// what the remaining branches cost; docs/performance.md, "The pair pass"). Two pairs at a time
// with SSE2 masks (h = d - (a_i + a_j); X_A = (X_A h) / h in the gap, X_A(h_min a') and
// Y_A(h_min a') at the floor); without SSE2 the one-pair kernel itself, pair by pair.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "engine/physics/batch_log.hpp"
#include "engine/physics/pair_kernels.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#define DENSA_PAIR_KERNELS_BATCH_SSE2 1
#endif

namespace densa::engine {

// The batch's m pairs: squared distances d2[q] and size classes cls[q] (index into table).
// For each pair in range (d2 < reach2): d[q], inv_d[q], X_A in xa[q], and, at the floor, Y_A in
// ya[q]; lub_on[q] when lubrication acts (gap or floor). A pair in the gap lists the argument
// a'/h of its logarithm in log_arg and its index q in log_of; Y_A = shear_prefactor ln(a'/h)
// is left to batch_shear_in_gap. Returns the number of logarithms. For a pair out of range
// xa = ya = 0 and lub_on = false; d and inv_d are then unspecified.
// Room: every array for m rounded up to even; when m is odd, d2[m] and cls[m] are written (the
// padding lane is out of range) and log_arg, log_of have room for one more.
inline std::size_t batch_lubrication_regimes(const PairConstants* table, double* d2, int* cls,
                                             std::size_t m, double* d, double* inv_d, double* xa,
                                             double* ya, bool* lub_on, double* log_arg,
                                             std::uint32_t* log_of) {
  std::size_t n_log = 0;
#ifdef DENSA_PAIR_KERNELS_BATCH_SSE2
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

// Y_A = shear_prefactor ln(a'/h) of the n_log pairs in the gap that batch_lubrication_regimes
// listed (argument log_arg[s] of pair log_of[s]), into ya. log_arg has room for n_log rounded up
// to even, log_val likewise (scratch).
inline void batch_shear_in_gap(const PairConstants* table, const int* cls, double* log_arg,
                               double* log_val, const std::uint32_t* log_of, std::size_t n_log,
                               double* ya) {
  log_batch(log_arg, log_val, n_log);
  for (std::size_t s = 0; s < n_log; ++s)
    ya[log_of[s]] = shear_resistance_from_log(table[cls[log_of[s]]], log_val[s]);
}

// The whole stage for m <= kCapacity pairs: for each pair in range (d2 < reach2) d, 1/d, and
// lub_on with X_A in xa and Y_A in ya, as lubrication_resistances gives them; for a pair out of
// range xa = ya = 0, lub_on = false. Room as batch_lubrication_regimes.
template <std::size_t kCapacity>
inline void batch_lubrication_resistances(const PairConstants* table, double* d2, int* cls,
                                          std::size_t m, double* d, double* inv_d, double* xa,
                                          double* ya, bool* lub_on) {
  double log_arg[kCapacity + 1], log_val[kCapacity + 1];
  std::uint32_t log_of[kCapacity + 1];
  const std::size_t n_log =
      batch_lubrication_regimes(table, d2, cls, m, d, inv_d, xa, ya, lub_on, log_arg, log_of);
  batch_shear_in_gap(table, cls, log_arg, log_val, log_of, n_log, ya);
}

}  // namespace densa::engine
