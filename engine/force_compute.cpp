#include "engine/force_compute.hpp"
#include "engine/parallel.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "engine/batch_log.hpp"
#include "engine/batch_resistances.hpp"
#include "engine/errors.hpp"
#include "engine/huge_pages.hpp"
#include "engine/prefetch.hpp"

namespace densa::engine {

ForceCompute::ForceCompute(const Parameters& p)
    : contact_{p.contact.kn, p.contact.kt, p.contact.friction},
      lubrication_{p.fluid.viscosity, p.lubrication.h_cut, p.lubrication.h_min},
      lubrication_on_(p.lubrication.enabled),
      prefetch_(prefetch_mode_from(p.run.prefetch)),
      viscosity_(p.fluid.viscosity) {}

double ForceCompute::pair_load_imbalance() const {
  double sum = 0.0, worst = 0.0;
  int used = 0;
  for (double t : thread_pair_seconds_) {
    if (t <= 0.0) continue;
    sum += t;
    worst = std::max(worst, t);
    ++used;
  }
  return used > 1 ? worst / (sum / used) - 1.0 : 0.0;
}

double ForceCompute::drag_coefficient(double radius) const {
  return 6.0 * M_PI * viscosity_ * radius;
}
double ForceCompute::rotational_drag_coefficient(double radius) const {
  return 8.0 * M_PI * viscosity_ * radius * radius * radius;
}

void ForceCompute::refresh_constants(const ParticleStore& p) {
  // One radius per size class (the bidisperse model of SPEC §1): the table depends on it.
  double radius_of[2] = {0.0, 0.0};
  for (std::size_t k = 0; k < p.size(); ++k) {
    double& a = radius_of[p.type[k] & 1];
    if (a == 0.0) a = p.radius[k];
    if (p.radius[k] != a)
      throw InputError(
          fmt::format("particles of size class {} have two radii ({} and {}): one radius per class",
                      p.type[k] & 1, a, p.radius[k]));
  }
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double ra = radius_of[a] > 0 ? radius_of[a] : 1.0;
      const double rb = radius_of[b] > 0 ? radius_of[b] : 1.0;
      constants_[a][b] = pair_constants(ra, rb, lubrication_, lubrication_on_);
    }
}

ContactForce ForceCompute::contact_forces(const ParticleStore& p, const PairList& pairs,
                                          const LeesEdwardsBox& box, std::size_t k) const {
  const std::uint32_t i = pairs.first()[k], j = pairs.second()[k];
  const PairConstants& c = constants_[p.type[i] & 1][p.type[j] & 1];
  const Vec3 r = box.minimum_image(p.position[i], p.position[j]).r;
  const PairGeometry g = pair_geometry(r, norm2(r), c);
  return spring_forces(contact_, g, pairs.history()[k]);
}

// Pairs per batch of the pair loop: enough independent square roots, divisions and logarithms
// to hide their latency, few enough for the batch's scratch arrays to stay in registers and L1.
constexpr std::size_t kPairBatch = 16;
// How many pairs ahead the contact-only loop and the far segments of the lubrication loop ask
// for the second particle's gathered fields (the batches of near pairs ask for theirs at their
// first stage: prefetch_partner_motion), and whether the pair loops prefetch: once those fields
// of all particles overflow L2 (docs/performance.md: at N = 10^5 the pair pass then takes
// 0.70-0.74 of its time contact only; with lubrication the batches' prefetch makes the step
// 1.08-1.15 times as fast at 10^5 and 10^6, thirteenth session; at N <= 10^4 the prefetches
// only cost instructions, 2-6 %).
constexpr std::size_t kPrefetchAhead = 64;
// How many particles ahead the per-particle pass asks for the pair records, and whether it
// does: once the records are well beyond L2 (measured here: 16 L2s, between N = 3 x 10^4,
// 7 MB of records, where it was neutral, and 10^5, 24 MB, where the pass took 0.70 of its
// time; 0.72-0.76 at 10^6; +20 % at 10^4, where the records are still in a cache).
constexpr std::size_t kRecordPrefetchAhead = 4;
// The pair pass offers its threads' busy times to PairRanges::rebalance over windows of this
// many evaluations.
constexpr int kBalanceWindow = 20;
// How many particles ahead the per-particle pass asks for the records another thread wrote: a
// line from the other core takes 250-270 ns here, some 20 particles of the pass (fourteenth
// session, 2 threads, in one process: 24 ahead instead of the ninth session's 8 took the pass's
// time to 0.95 at N = 10^4).
constexpr std::size_t kRemoteRecordsAhead = 24;
// How many particles ahead the per-particle pass of a team asks for the lines it writes that the
// other thread had: the velocities and spins its pair pass read as partners, and the sums its
// pair pass added to (docs/performance.md, fourteenth session: with the records 24 ahead, the
// pass's time 0.69 at N = 10^3 and 0.73 at 10^4 on 2 threads, the step 1.04 and 1.05).
constexpr std::size_t kSharedLinesAhead = 16;

namespace {

bool gathers_exceed_l2(std::size_t n) {
  return n * (3 * sizeof(Vec3) + sizeof(std::int32_t)) > l2_cache_bytes();
}

bool records_exceed_caches(std::size_t npairs) {
  return npairs * sizeof(PairSum) > 16 * l2_cache_bytes();
}

}  // namespace

// The pair loop (SPEC §1 items 2 and 3). With lubrication, batch by batch in three stages:
// images and squared distances; square roots, 1/d and the lubrication resistances
// (independent across the batch, so their latencies overlap); the forces. The same arithmetic
// as one pair at a time, so the same bits. Everything it reads repeatedly is a local copy or a
// raw pointer, so the compiler keeps it in registers across the byte-sized state stores.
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
  // T_j = a_j tu, SPEC §1 torques): into the per-particle sums, in pair order; as the pair's
  // record on a detail step, and when it lies beyond a cut particle's home range.
  auto deposit = [&](std::size_t k, std::uint32_t i, std::uint32_t j, const PairSum& s) {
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
  auto apart = [&](std::size_t k) {
    if (kDetail || (cuts && cuts[k])) out_sum[k] = PairSum{};
    out_state[k] = kPairApart;
    if constexpr (kDetail) out_hydro[k] = Vec3{};
    Vec3& xi = history[k];
    if (xi.x != 0.0 || xi.y != 0.0 || xi.z != 0.0) xi = Vec3{};
  };
  // A pair in range, from its image r (|r| = d, 1/d) and its lubrication resistances.
  auto interact = [&](std::size_t k, const PairConstants& c, const Vec3& r, double d, double inv_d,
                      int y_image, bool lub_on, double xa, double ya) {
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
        // asked for, which stages 1 and 2 then hide
        for (std::size_t q = 0; q < m; ++q) {
          const std::uint32_t i = first[kb + q], j = second[kb + q];
          if (prefetch_partners) prefetch_partner_motion(j, velocity, omega, sums_out);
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
        // 2. d, 1/d and the lubrication resistances X_A, Y_A (SPEC §1 item 2) of pairs in range,
        // without a branch on the regime (engine/batch_resistances.hpp); the logarithms of Y_A
        // two at a time (log_batch)
        double log_arg[kPairBatch + 1], log_val[kPairBatch + 1];
        std::uint32_t log_of[kPairBatch + 1];
        const std::size_t n_log =
            batch_resistances(table, d2, cls, m, d, inv_d, xa, ya, lub_on, log_arg, log_of);
        log_batch(log_arg, log_val, n_log);
        for (std::size_t s = 0; s < n_log; ++s)
          ya[log_of[s]] = table[cls[log_of[s]]].shear_prefactor * log_val[s];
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

ForceStats ForceCompute::compute(ParticleStore& p, PairList& pairs, const LeesEdwardsBox& box,
                                 const Activity& activity, double time, double dt, double half_kick,
                                 bool detail) {
  ForceStats stats;
  evaluate(nullptr, stats, p, pairs, box, activity, time, dt, half_kick, detail);
  return stats;
}

bool ForceCompute::compute_after(Opening& opening, ForceStats& stats, ParticleStore& p,
                                 PairList& pairs, const LeesEdwardsBox& box,
                                 const Activity& activity, double time, double dt, double half_kick,
                                 bool detail) {
  return evaluate(&opening, stats, p, pairs, box, activity, time, dt, half_kick, detail);
}

bool ForceCompute::evaluate(Opening* opening, ForceStats& stats, ParticleStore& p, PairList& pairs,
                            const LeesEdwardsBox& box, const Activity& activity, double time,
                            double dt, double half_kick, bool detail) {
  const double t0 = omp_get_wtime();
  pair_forces_.resize(pairs.size(), detail);
  // Pair constants depend only on the two size classes: a 2x2 table, refreshed when the pair
  // list is rebuilt.
  if (table_build_ != pairs.builds()) {
    refresh_constants(p);
    table_build_ = pairs.builds();
  }
  const std::size_t nthreads = static_cast<std::size_t>(omp_get_max_threads());
  if (thread_pair_seconds_.size() < nthreads) thread_pair_seconds_.resize(nthreads, 0.0);

  const PairSum* sum = pair_forces_.sum.data();
  const auto& start = pairs.incident_start();
  const auto& incident = pairs.incident();
  const bool active_on = activity.on_at(time);
  const double fa = activity.force();
  const double runs = activity.runs_since_start(time);
  const Vec3 vorticity = box.flow_vorticity();
  const std::size_t n = p.size();
  const bool in_team = opens_team(n);
  ranges_.update(pairs, n, in_team ? nthreads : 1);
  if (range_seconds_.size() != ranges_.ranges()) range_seconds_.assign(ranges_.ranges(), 0.0);
  if (particle_sum_.size() != n) assign_on_huge_pages(particle_sum_, n, PairSum{});
  PairSum* particle_sum = particle_sum_.data();
  const std::uint8_t* particle_cut = ranges_.particle_cuts();
  const std::uint32_t* records_start = ranges_.records_from();
  prefetch_partners_ = prefetch_ == PrefetchMode::on ||
                       (prefetch_ == PrefetchMode::automatic && gathers_exceed_l2(n));
  prefetch_records_ = prefetch_ == PrefetchMode::on ||
                      (prefetch_ == PrefetchMode::automatic && records_exceed_caches(pairs.size()));
  const bool prefetch_records = prefetch_records_;
  double max_overlap = 0.0;
  bool finite = true;
  double t1 = t0, t_opened = t0;

  // The pass, run by each thread of the team (or alone, without a region: opens_team).
  auto pass = [&] {
    const auto me = static_cast<std::size_t>(omp_get_thread_num());
    ThreadResult& mine = thread_result_[me];
    const bool teamed = omp_get_num_threads() > 1;
    // Waits are timed in a team only (a thread alone never waits).
    auto timed_wait = [&](double& waited) {
      const double from = teamed ? omp_get_wtime() : 0.0;
      barrier_.wait(omp_get_num_threads());
      if (teamed) waited = omp_get_wtime() - from;
    };
    mine.wait_after_opening = mine.wait_after_pairs = 0.0;
    if (opening) {
      opening->run(omp_get_thread_num(), omp_get_num_threads());
      timed_wait(mine.wait_after_opening);
#pragma omp master
      t_opened = omp_get_wtime();
      if (!opening->proceed(omp_get_num_threads())) {
        if (teamed) mine.done_at = omp_get_wtime();
        return;
      }
    }
    // ---- pair pass ------------------------------------------------------------------------
    double thread_max_overlap = 0.0;
    const double busy_from = omp_get_wtime();
    if (lubrication_on_) {
      if (detail) {
        pair_pass<true, true>(p, pairs, box, dt, thread_max_overlap);
      } else {
        pair_pass<true, false>(p, pairs, box, dt, thread_max_overlap);
      }
    } else {
      if (detail) {
        pair_pass<false, true>(p, pairs, box, dt, thread_max_overlap);
      } else {
        pair_pass<false, false>(p, pairs, box, dt, thread_max_overlap);
      }
    }
    const double busy = omp_get_wtime() - busy_from;
    thread_pair_seconds_[me] += busy;
    // One range per thread (the whole team): the busy time is that range's.
    if (static_cast<std::size_t>(omp_get_num_threads()) == ranges_.ranges())
      range_seconds_[me] += busy;
    mine.max_overlap = thread_max_overlap;
    timed_wait(mine.wait_after_pairs);
#pragma omp master
    t1 = omp_get_wtime();

    // ---- particle pass: own pairs in fixed order, one-body forces, closing kick -----------
    // Each thread finishes the particles its pair ranges list first, whose sums it holds.
    bool thread_finite = true;
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    for (std::size_t range = me; range < ranges_.ranges(); range += team)
      for (std::size_t i = ranges_.particle_begin(range); i < ranges_.particle_end(range); ++i) {
        Vec3 f{}, t{};
        std::uint32_t records_from = start[i + 1];  // no records
        if (detail) {
          records_from = start[i];
          if (prefetch_records && i + kRecordPrefetchAhead < n)
            prefetch_pair_records(start[i + kRecordPrefetchAhead],
                                  start[i + kRecordPrefetchAhead + 1], incident.data(), sum);
        } else {
          // Added up in the pair pass, in pair order (for a cut particle, its home range's
          // pairs, the first terms); cleared for the next evaluation.
          f = particle_sum[i].force;
          t = particle_sum[i].torque_unit;
          particle_sum[i] = PairSum{};
          if (particle_cut && particle_cut[i]) records_from = records_start[i];
          // Records another thread wrote come from its cache, a round trip between cores each:
          // asked for a few particles ahead (docs/performance.md, ninth session).
          const std::size_t ahead = i + kRemoteRecordsAhead;
          if (particle_cut && ahead < n && (particle_cut[ahead] & kRecordsElsewhere))
            prefetch_pair_records(records_start[ahead], start[ahead + 1], incident.data(), sum);
          // The closing kick's stores and the sum's clearing wait for the lines the other thread
          // holds (the particles near the seams of the pair list), unless they are asked for
          // first, for writing.
          if (particle_cut && i + kSharedLinesAhead < n)
            prefetch_shared_lines(i + kSharedLinesAhead, p.velocity.data(), p.omega.data(),
                                  particle_sum);
        }
        // Then the records, in pair order: the same sum.
        for (std::uint32_t e = records_from; e < start[i + 1]; ++e) {
          const std::uint32_t entry = incident[e];
          const PairSum& s = sum[entry >> 1];
          if (entry & 1U) {
            f -= s.force;
          } else {
            f += s.force;
          }
          t += s.torque_unit;
        }
        const double a = p.radius[i];
        t *= a;
        // Stokes drag F = 6 pi eta a (U(r) - u), T = 8 pi eta a^3 (Omega - w)  (SPEC §1 item 1)
        f += drag_coefficient(a) * (box.flow_velocity(p.position[i]) - p.velocity[i]);
        t += rotational_drag_coefficient(a) * (vorticity - p.omega[i]);
        // Activity F_a e_i (SPEC §1 item 4)
        if (active_on && p.active[i]) f += fa * activity.run_direction(p.id[i], runs, p.tumble[i]);
        f += p.external_force[i];
        p.force[i] = f;
        p.torque[i] = t;
        // Closing half kick of velocity Verlet (SPEC §1 "Dynamics"), while f and t are at hand.
        if (half_kick > 0.0) {
          p.velocity[i] += (half_kick / p.mass[i]) * f;
          p.omega[i] += (half_kick / p.inertia[i]) * t;
        }
        thread_finite = thread_finite && std::isfinite(f.x + f.y + f.z + t.x + t.y + t.z);
      }
    mine.finite = thread_finite;
    if (teamed) mine.done_at = omp_get_wtime();
  };
  if (thread_result_.size() < nthreads) thread_result_.resize(nthreads);
  int team_size = 1;
  if (in_team) {
    const double region_from = omp_get_wtime();
#pragma omp parallel
    {
#pragma omp master
      team_size = omp_get_num_threads();
      pass();
    }
    const double region_to = omp_get_wtime();
    if (team_size > 1) {
      for (int r = 0; r < team_size; ++r) {
        const ThreadResult& result = thread_result_[static_cast<std::size_t>(r)];
        team_waits_.after_opening += result.wait_after_opening;
        team_waits_.after_pairs += result.wait_after_pairs;
        team_waits_.at_end += std::max(0.0, region_to - result.done_at);
      }
      team_waits_.team_seconds += team_size * (region_to - region_from);
    }
  } else {
    pass();
  }
  opening_seconds = t_opened - t0;
  opening_team = team_size;
  if (opening && !opening->proceed(team_size)) return false;
  for (int r = 0; r < team_size; ++r) {
    const ThreadResult& result = thread_result_[static_cast<std::size_t>(r)];
    max_overlap = std::max(max_overlap, result.max_overlap);
    finite = finite && result.finite;
  }
  const double t2 = omp_get_wtime();
  pair_seconds += t1 - t_opened;
  reduce_seconds += t2 - t1;
  // Every kBalanceWindow evaluations, the threads' shares of the pairs may move towards their
  // speeds (PairRanges::rebalance).
  if (++balance_window_ == kBalanceWindow) {
    ranges_.rebalance(range_seconds_);
    range_seconds_.assign(range_seconds_.size(), 0.0);
    balance_window_ = 0;
  }

  stats.max_overlap = max_overlap;
  stats.finite = finite;
  return true;
}

}  // namespace densa::engine
