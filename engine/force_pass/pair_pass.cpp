// ForceCompute's pair pass (the pair loop of engine/force_pass/force_compute.hpp, step 1), in its
// own file: the batched lubrication loop and the contact-only loop, instantiated for the eight
// (lubrication, detail, repulsion) cases that ForceCompute::evaluate calls.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "engine/force_pass/force_compute.hpp"
#include "engine/parallel/prefetch.hpp"
#include "engine/physics/pair_kernels_batch.hpp"

namespace densa::engine {

namespace {

// Pairs per batch of the pair loop: enough independent square roots, divisions and logarithms
// to hide their latency, and partners asked for at stage 1 to hide theirs; few enough for the
// batch's scratch arrays (2.5 KB at 32) to stay in L1. With the force stage inlined, 32 against
// 16: the pair pass 0.96-0.99 of its time at N = 10^4-10^6, the same at 10^3; 8 is 1.05, 64
// 0.98 at 10^5 (bench/compare_builds.sh; docs/performance.md, "The pair pass").
constexpr std::size_t kPairBatch = 32;
// How many pairs ahead the contact-only loop and the far segments of the lubrication loop ask
// for the second particle's gathered fields (the batches of near pairs ask for theirs at their
// first stage: prefetch_partner_motion), and whether the pair loops prefetch: once those fields
// of all particles overflow L2 (docs/performance.md: at N = 10^5 the pair pass then takes
// 0.70-0.74 of its time contact only; with lubrication the batches' prefetch makes the step
// 1.08-1.15 times as fast at 10^5 and 10^6, "Memory"; at N <= 10^4 the prefetches
// only cost instructions, 2-6 %).
constexpr std::size_t kPrefetchAhead = 64;

#define DENSA_INLINE __attribute__((always_inline)) inline

// One thread's pair loop over its ranges. Everything it reads repeatedly is a copy or a raw
// pointer held in this local object, and every member function is inlined by force, so the
// compiler keeps them in registers across the byte-sized state stores. (Left to itself, GCC makes
// interact() a function of its own, called for every pair in range with nine arguments, and the
// call takes 0.10-0.13 of the pair pass's time: docs/performance.md, "The pair pass";
// tests/engine/parallel/prefetch_emitted_test.sh.) The size-class table stays in the caller: its
// address goes to the batched resistances, and this object's must not escape.
//
// The repulsion is a template case of its own: as a run-time flag tested for every pair in range
// it took the full model (repulsion off) 0.94 of its speed (bench/compare_builds.sh -r 12,
// `full`).
template <bool kLubrication, bool kDetail, bool kRepulsion>
struct PairLoop {
  const std::uint32_t* first;
  const std::uint32_t* second;
  Vec3* history;
  const Vec3* position;
  const Vec3* velocity;
  const Vec3* omega;
  const std::int32_t* type;
  PairSum* out_sum;
  std::uint8_t* out_state;
  Vec3* out_hydro;
  PairSum* particle_sum;
  // The partners' sums are prefetched too, unless the pass writes records.
  PairSum* sums_out;
  const std::uint8_t* cuts;
  const PairConstants* table;  // [2 * class_i + class_j]
  LeesEdwardsBox box;
  ContactModel contact;
  double dt;
  bool prefetch_partners;
  double repulsion_length;
  double worst = 0.0;  // the largest overlap delta / a' met

  DENSA_INLINE const PairConstants& constants_of(std::uint32_t i, std::uint32_t j) const {
    return table[2 * (type[i] & 1) + (type[j] & 1)];
  }

  // The pair's share of its particles' sums (force on i, torque per unit radius: T_i = a_i tu,
  // T_j = a_j tu, docs/model.md, "Forces"): into the per-particle sums, in pair order; as the
  // pair's record on a detail step, and when it lies beyond a cut particle's home range.
  DENSA_INLINE void deposit(std::size_t k, std::uint32_t i, std::uint32_t j, const PairSum& s) {
    if constexpr (kDetail) {
      out_sum[k] = s;
    } else {
      const std::uint8_t cut = cuts ? cuts[k] : 0;
      if (cut) out_sum[k] = s;
      if (!(cut & kFirstIsCut)) {
        particle_sum[i].force += s.force;
        particle_sum[i].torque_unit += s.torque_unit;
      }
      if (!(cut & kSecondIsCut)) {
        particle_sum[j].force -= s.force;
        particle_sum[j].torque_unit += s.torque_unit;
      }
    }
  }

  // A spring left from an earlier contact is erased. Only when there is one, so that the history
  // of the many pairs never in contact stays clean in the cache.
  DENSA_INLINE void erase_spring(std::size_t k) {
    Vec3& xi = history[k];
    if (xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0) xi = Vec3{};
  }

  // Apart: zero forces and the state. A zero changes no sum (a sum that starts at +0 is never
  // -0), so only records get it.
  DENSA_INLINE void apart(std::size_t k) {
    if (kDetail || (cuts && cuts[k])) out_sum[k] = PairSum{};
    out_state[k] = kPairApart;
    if constexpr (kDetail) out_hydro[k] = Vec3{};
    erase_spring(k);
  }

  // A pair in range, from its image r (|r| = d, 1/d) and its lubrication resistances.
  DENSA_INLINE void interact(std::size_t k, const PairConstants& c, const Vec3& r, double d,
                             double inv_d, int y_image, bool lub_on, double xa, double ya) {
    const std::uint32_t i = first[k], j = second[k];
    const PairGeometry g = pair_geometry(r, d, inv_d, c);
    const Vec3 du_lin = box.velocity_difference(velocity[i], velocity[j], y_image);
    const Vec3 du = surface_velocity_difference(g, du_lin, omega[i], omega[j]);
    Vec3 f_contact{}, f_hydro{}, f_tangential{};
    std::uint8_t state = kPairApart;
    if (lub_on) {
      LubricationForce lub;
      lubrication_force(g, du, xa, ya, lub);
      f_hydro = lub.squeeze + lub.shear;
      f_tangential = lub.shear;
      state = kPairLubrication;
    }
    if (g.h < 0.0) {
      const ContactForce cf = contact_force(contact, g, du, dt, history[k]);
      f_contact = cf.normal + cf.tangential;
      f_tangential += cf.tangential;
      state = static_cast<std::uint8_t>(kPairContact | (cf.sliding ? kPairSliding : 0) |
                                        (cf.below_critical_load ? kPairBelowCriticalLoad : 0));
      const double ov = -g.h / g.a_min;
      if (ov > worst) worst = ov;
    } else {
      erase_spring(k);  // the contact broke (or never formed)
    }
    Vec3 f_pair = f_contact + f_hydro;
    // The repulsion, within its range h_R (also in an overlap): central, no torque.
    if constexpr (kRepulsion) {
      if (g.h < c.repulsion_gap) {
        f_pair += repulsion_magnitude(c.repulsion_amplitude, repulsion_length, g.h) * g.n;
        state = static_cast<std::uint8_t>(state | kPairRepulsion);
      }
    }
    // T_i = -l_i n x F_t = a_i * (-(d/(a_i+a_j)) n x F_t)
    deposit(k, i, j, PairSum{f_pair, (-g.arm_scale) * cross(g.n, f_tangential)});
    out_state[k] = state;
    if constexpr (kDetail) out_hydro[k] = f_hydro;
  }

  // The far partner's gathered fields, kPrefetchAhead pairs ahead of k.
  DENSA_INLINE void prefetch_ahead(std::size_t k, std::size_t k_end) const {
    if (prefetch_partners && k + kPrefetchAhead < k_end)
      prefetch_partner(second, k + kPrefetchAhead, position, velocity, omega, type, sums_out);
  }

  // Contact only: little work per pair and most pairs of the list apart (the skin), so one pair
  // at a time (staging measured 20 % slower here).
  DENSA_INLINE void contact_range(std::size_t k_begin, std::size_t k_end) {
    for (std::size_t k = k_begin; k < k_end; ++k) {
      prefetch_ahead(k, k_end);
      const std::uint32_t i = first[k], j = second[k];
      const PairConstants& c = constants_of(i, j);
      const PairImage img = box.minimum_image(position[i], position[j]);
      const double d2 = norm2(img.r);
      if (!(d2 < c.reach2)) {
        apart(k);
        continue;
      }
      const double d = std::sqrt(d2);
      interact(k, c, img.r, d, 1.0 / d, img.y_image, false, 0.0, 0.0);
    }
  }

  // The scratch of one batch of the lubrication loop.
  struct Batch {
    Vec3 r[kPairBatch];
    double d2[kPairBatch], d[kPairBatch], inv_d[kPairBatch], xa[kPairBatch], ya[kPairBatch];
    int y_image[kPairBatch], cls[kPairBatch];
    bool lub_on[kPairBatch];
  };

  // Batch stage 1: images and squared distances; and the partners' lines that stage 3 reads are
  // asked for, which stages 1 and 2 then hide, with the positions and types of the next batch's
  // partners (without it their loads are the pass's hottest instructions at N = 10^5 in perf
  // annotate; the positions 32 pairs ahead, not 64 or 128, make the step 1.02-1.04 times as fast
  // at 10^5-10^6, the types 1.03 more at 10^5: docs/performance.md, "Memory").
  DENSA_INLINE void batch_images(Batch& b, std::size_t kb, std::size_t m, std::size_t k_end) {
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t i = first[kb + q], j = second[kb + q];
      if (prefetch_partners) {
        prefetch_partner_motion(j, velocity, omega, sums_out);
        // what the next batch's stage 1 reads of its partners
        if (kb + q + kPairBatch < k_end) {
          const std::uint32_t next = second[kb + q + kPairBatch];
          prefetch_line(&position[next]);
          prefetch_line(&type[next]);
        }
      }
      b.cls[q] = 2 * (type[i] & 1) + (type[j] & 1);
      const PairImage img = box.minimum_image(position[i], position[j]);
      // Component by component: copying the whole Vec3 from the stack right after its parts
      // were stored there stalled on store-to-load forwarding (a 16-byte load across two 8-byte
      // stores; perf annotate: 14 % of the step at N = 10^3).
      b.r[q].x = img.r.x;
      b.r[q].y = img.r.y;
      b.r[q].z = img.r.z;
      b.y_image[q] = img.y_image;
      b.d2[q] = norm2(img.r);
    }
  }

  // Pairs kb .. kb + m (m <= kPairBatch), in three stages: images and squared distances; square
  // roots, 1/d and the lubrication resistances (independent across the batch, so their latencies
  // overlap); the forces. The same arithmetic as one pair at a time, so the same bits.
  DENSA_INLINE void batch(Batch& b, std::size_t kb, std::size_t m, std::size_t k_end) {
    batch_images(b, kb, m, k_end);
    // 2. d, 1/d and the lubrication resistances X_A, Y_A (docs/model.md, "Forces") of pairs in
    // range, without a branch on the regime, the logarithms of Y_A two at a time: the batched
    // twin of lubrication_resistances (engine/physics/pair_kernels_batch.hpp)
    batch_lubrication_resistances<kPairBatch>(table, b.d2, b.cls, m, b.d, b.inv_d, b.xa, b.ya,
                                              b.lub_on);
    // 3. forces
    for (std::size_t q = 0; q < m; ++q) {
      const std::size_t k = kb + q;
      if (!(b.d2[q] < table[b.cls[q]].reach2)) {
        apart(k);
      } else {
        interact(k, table[b.cls[q]], b.r[q], b.d[q], b.inv_d[q], b.y_image[q], b.lub_on[q], b.xa[q],
                 b.ya[q]);
      }
    }
  }

  // With lubrication, the range's segments of the list (PairList): near ones in batches; of the
  // far ones, the few that came into range go through the same stages alone (so the same bits).
  DENSA_INLINE void lubrication_range(std::size_t k_begin, std::size_t k_end,
                                      const std::vector<std::size_t>& seg) {
    Batch b;
    std::size_t s =
        static_cast<std::size_t>(std::upper_bound(seg.begin(), seg.end(), k_begin) - seg.begin()) -
        1;
    for (std::size_t k = k_begin; k < k_end; ++s) {
      const std::size_t seg_end = std::min(seg[s + 1], k_end);
      if (s % 2 == 0) {
        for (std::size_t kb = k; kb < seg_end; kb += kPairBatch)
          batch(b, kb, std::min(kPairBatch, seg_end - kb), k_end);
      } else {
        for (std::size_t q = k; q < seg_end; ++q) {
          prefetch_ahead(q, k_end);
          const std::uint32_t i = first[q], j = second[q];
          if (norm2(box.minimum_image(position[i], position[j]).r) < constants_of(i, j).reach2) {
            batch(b, q, 1, k_end);
          } else {
            apart(q);
          }
        }
      }
      k = seg_end;
    }
  }
};

#undef DENSA_INLINE

}  // namespace

// The pair loop (docs/model.md, "Forces": lubrication and contact), PairLoop's. Thread t takes
// ranges t, t + T, ... of PairRanges (one each when the team is complete).
template <bool kLubrication, bool kDetail, bool kRepulsion>
void ForceCompute::pair_pass(ParticleStore& p, PairList& pairs, const LeesEdwardsBox& box,
                             double dt, double& max_overlap) {
  PairConstants table[4];  // [2 * class_i + class_j]
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) table[2 * a + b] = constants_[a][b];
  PairForces& pf = pair_forces_;
  PairLoop<kLubrication, kDetail, kRepulsion> loop{pairs.first().data(),
                                                   pairs.second().data(),
                                                   pairs.history().data(),
                                                   p.position.data(),
                                                   p.velocity.data(),
                                                   p.omega.data(),
                                                   p.type.data(),
                                                   pf.sum.data(),
                                                   pf.state.data(),
                                                   pf.hydro.data(),
                                                   particle_sum_.data(),
                                                   kDetail ? nullptr : particle_sum_.data(),
                                                   ranges_.pair_cuts(),
                                                   table,
                                                   box,
                                                   contact_,
                                                   dt,
                                                   prefetch_.partners(),
                                                   repulsion_.length};

  const auto nt = static_cast<std::size_t>(omp_get_num_threads());
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  for (std::size_t range = t; range < ranges_.ranges(); range += nt) {
    if constexpr (kLubrication) {
      loop.lubrication_range(ranges_.begin(range), ranges_.end(range), pairs.segment_start());
    } else {
      loop.contact_range(ranges_.begin(range), ranges_.end(range));
    }
  }
  if (loop.worst > max_overlap) max_overlap = loop.worst;
}

template void ForceCompute::pair_pass<true, true, true>(ParticleStore&, PairList&,
                                                        const LeesEdwardsBox&, double, double&);
template void ForceCompute::pair_pass<true, true, false>(ParticleStore&, PairList&,
                                                         const LeesEdwardsBox&, double, double&);
template void ForceCompute::pair_pass<true, false, true>(ParticleStore&, PairList&,
                                                         const LeesEdwardsBox&, double, double&);
template void ForceCompute::pair_pass<true, false, false>(ParticleStore&, PairList&,
                                                          const LeesEdwardsBox&, double, double&);
template void ForceCompute::pair_pass<false, true, true>(ParticleStore&, PairList&,
                                                         const LeesEdwardsBox&, double, double&);
template void ForceCompute::pair_pass<false, true, false>(ParticleStore&, PairList&,
                                                          const LeesEdwardsBox&, double, double&);
template void ForceCompute::pair_pass<false, false, true>(ParticleStore&, PairList&,
                                                          const LeesEdwardsBox&, double, double&);
template void ForceCompute::pair_pass<false, false, false>(ParticleStore&, PairList&,
                                                           const LeesEdwardsBox&, double, double&);

}  // namespace densa::engine
