// ForceCompute's pair pass (the pair loop of engine/force_pass/force_compute.hpp, step 1), in its
// own file: the batched lubrication loop and the contact-only loop, instantiated for the four
// (lubrication, detail) cases that ForceCompute::evaluate calls.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "engine/force_pass/force_compute.hpp"
#include "engine/parallel/prefetch.hpp"
#include "engine/physics/pair_kernels_batch.hpp"

namespace densa::engine {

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
// The pair loop (docs/model.md, "Forces": lubrication and contact). With lubrication, batch by
// batch in three stages: images and squared distances; square roots, 1/d and the lubrication
// resistances (independent across the batch, so their latencies overlap); the forces. The same
// arithmetic as one pair at a time, so the same bits. Everything it reads repeatedly is a local
// copy or a raw pointer, so the compiler keeps it in registers across the byte-sized state stores.
// Thread t takes ranges t, t + T, ... of PairRanges (one each when the team is complete).
template <bool kLubrication, bool kDetail>
void ForceCompute::pair_pass(ParticleStore& p, PairList& pairs, const LeesEdwardsBox& box_ref,
                             double dt, double& max_overlap) {
  const std::uint32_t* first = pairs.first().data();
  const std::uint32_t* second = pairs.second().data();
  Vec3* history = pairs.history().data();
  const Vec3* position = p.position.data();
  const Vec3* velocity = p.velocity.data();
  const Vec3* omega = p.omega.data();
  const std::int32_t* type = p.type.data();
  PairForces& pf = pair_forces_;
  PairSum* out_sum = pf.sum.data();
  std::uint8_t* out_state = pf.state.data();
  Vec3* out_hydro = pf.hydro.data();
  const LeesEdwardsBox box = box_ref;
  const ContactModel contact = contact_;
  PairConstants table[4];  // [2 * class_i + class_j]
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) table[2 * a + b] = constants_[a][b];
  double worst = 0.0;

  const auto nt = static_cast<std::size_t>(omp_get_num_threads());
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const bool prefetch_partners = prefetch_partners_;
  PairSum* particle_sum = particle_sum_.data();
  const std::uint8_t* cuts = ranges_.pair_cuts();
  // The pair's share of its particles' sums (force on i, torque per unit radius: T_i = a_i tu,
  // T_j = a_j tu, docs/model.md, "Forces"): into the per-particle sums, in pair order; as the
  // pair's record on a detail step, and when it lies beyond a cut particle's home range.
  auto deposit = [&](std::size_t k, std::uint32_t i, std::uint32_t j, const PairSum& s)
      __attribute__((always_inline)) {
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
  };
  // Apart: zero forces and the state; a spring left from an earlier contact is erased. A zero
  // changes no sum (a sum that starts at +0 is never -0), so only records get it.
  auto apart = [&](std::size_t k) __attribute__((always_inline)) {
    if (kDetail || (cuts && cuts[k])) out_sum[k] = PairSum{};
    out_state[k] = kPairApart;
    if constexpr (kDetail) out_hydro[k] = Vec3{};
    Vec3& xi = history[k];
    if (xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0) xi = Vec3{};
  };
  // A pair in range, from its image r (|r| = d, 1/d) and its lubrication resistances. Every
  // lambda of the pass is inlined by force: left to itself, GCC makes this one a function of its
  // own, called for every pair in range with nine arguments, and the call takes 0.10-0.13 of the
  // pair pass's time (docs/performance.md, "The pair pass"; tests/prefetch_emitted_test.sh).
  auto interact = [&](std::size_t k, const PairConstants& c, const Vec3& r, double d, double inv_d,
                      int y_image, bool lub_on, double xa, double ya)
      __attribute__((always_inline)) {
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
      state = static_cast<std::uint8_t>(kPairContact | (cf.sliding ? kPairSliding : 0));
      const double ov = -g.h / g.a_min;
      if (ov > worst) worst = ov;
    } else {
      // The contact broke (or never formed): erase the spring. Only when there is one, so that
      // the history of the many pairs never in contact stays clean in the cache.
      Vec3& xi = history[k];
      if (xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0) xi = Vec3{};
    }
    // T_i = -l_i n x F_t = a_i * (-(d/(a_i+a_j)) n x F_t)
    deposit(k, i, j, PairSum{f_contact + f_hydro, (-g.arm_scale) * cross(g.n, f_tangential)});
    out_state[k] = state;
    if constexpr (kDetail) out_hydro[k] = f_hydro;
  };

  // The partners' sums are written too, unless the pass writes records.
  PairSum* const sums_out = kDetail ? nullptr : particle_sum;
  for (std::size_t range = t; range < ranges_.ranges(); range += nt) {
    const std::size_t k_begin = ranges_.begin(range), k_end = ranges_.end(range);
    if constexpr (!kLubrication) {
      // Contact only: little work per pair and most pairs of the list apart (the skin), so one
      // pair at a time (staging measured 20 % slower here).
      for (std::size_t k = k_begin; k < k_end; ++k) {
        if (prefetch_partners && k + kPrefetchAhead < k_end)
          prefetch_partner(second, k + kPrefetchAhead, position, velocity, omega, type, sums_out);
        const std::uint32_t i = first[k], j = second[k];
        const PairConstants& c = table[2 * (type[i] & 1) + (type[j] & 1)];
        const PairImage img = box.minimum_image(position[i], position[j]);
        const double d2 = norm2(img.r);
        if (!(d2 < c.reach2)) {
          apart(k);
          continue;
        }
        const double d = std::sqrt(d2);
        interact(k, c, img.r, d, 1.0 / d, img.y_image, false, 0.0, 0.0);
      }
    } else {
      Vec3 r[kPairBatch];
      double d2[kPairBatch], d[kPairBatch], inv_d[kPairBatch], xa[kPairBatch], ya[kPairBatch];
      int y_image[kPairBatch], cls[kPairBatch];
      bool lub_on[kPairBatch];
      // Pairs kb .. kb + m (m <= kPairBatch), in three stages.
      auto batch = [&](std::size_t kb, std::size_t m) __attribute__((always_inline)) {
        // 1. images and squared distances; and the partners' lines that stage 3 reads are
        // asked for, which stages 1 and 2 then hide, with the positions and types of the next
        // batch's partners (without it their loads are the pass's hottest instructions at
        // N = 10^5 in perf annotate; the positions 32 pairs ahead, not 64 or 128, make the step
        // 1.02-1.04 times as fast at 10^5-10^6, the types 1.03 more at 10^5: docs/performance.md,
        // "Memory")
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
          cls[q] = 2 * (type[i] & 1) + (type[j] & 1);
          const PairImage img = box.minimum_image(position[i], position[j]);
          // Component by component: copying the whole Vec3 from the stack right after its parts
          // were stored there stalled on store-to-load forwarding (a 16-byte load across two
          // 8-byte stores; perf annotate: 14 % of the step at N = 10^3).
          r[q].x = img.r.x;
          r[q].y = img.r.y;
          r[q].z = img.r.z;
          y_image[q] = img.y_image;
          d2[q] = norm2(img.r);
        }
        // 2. d, 1/d and the lubrication resistances X_A, Y_A (docs/model.md, "Forces") of pairs in
        // range, without a branch on the regime, the logarithms of Y_A two at a time: the
        // batched twin of lubrication_resistances (engine/physics/pair_kernels_batch.hpp)
        batch_lubrication_resistances<kPairBatch>(table, d2, cls, m, d, inv_d, xa, ya, lub_on);
        // 3. forces
        for (std::size_t q = 0; q < m; ++q) {
          const std::size_t k = kb + q;
          const PairConstants& c = table[cls[q]];
          if (!(d2[q] < c.reach2)) {
            apart(k);
          } else {
            interact(k, c, r[q], d[q], inv_d[q], y_image[q], lub_on[q], xa[q], ya[q]);
          }
        }
      };
      // The range's segments of the list (PairList): near ones in batches; of the far ones, the
      // few that came into range go through the same stages alone (so the same bits).
      const std::vector<std::size_t>& seg = pairs.segment_start();
      std::size_t s = static_cast<std::size_t>(std::upper_bound(seg.begin(), seg.end(), k_begin) -
                                               seg.begin()) -
                      1;
      for (std::size_t k = k_begin; k < k_end; ++s) {
        const std::size_t seg_end = std::min(seg[s + 1], k_end);
        if (s % 2 == 0) {
          for (std::size_t kb = k; kb < seg_end; kb += kPairBatch)
            batch(kb, std::min(kPairBatch, seg_end - kb));
        } else {
          for (std::size_t q = k; q < seg_end; ++q) {
            if (prefetch_partners && q + kPrefetchAhead < k_end)
              prefetch_partner(second, q + kPrefetchAhead, position, velocity, omega, type,
                               sums_out);
            const std::uint32_t i = first[q], j = second[q];
            const PairConstants& c = table[2 * (type[i] & 1) + (type[j] & 1)];
            if (norm2(box.minimum_image(position[i], position[j]).r) < c.reach2) {
              batch(q, 1);
            } else {
              apart(q);
            }
          }
        }
        k = seg_end;
      }
    }
  }
  if (worst > max_overlap) max_overlap = worst;
}

template void ForceCompute::pair_pass<true, true>(ParticleStore&, PairList&, const LeesEdwardsBox&,
                                                  double, double&);
template void ForceCompute::pair_pass<true, false>(ParticleStore&, PairList&, const LeesEdwardsBox&,
                                                   double, double&);
template void ForceCompute::pair_pass<false, true>(ParticleStore&, PairList&, const LeesEdwardsBox&,
                                                   double, double&);
template void ForceCompute::pair_pass<false, false>(ParticleStore&, PairList&,
                                                    const LeesEdwardsBox&, double, double&);

}  // namespace densa::engine
