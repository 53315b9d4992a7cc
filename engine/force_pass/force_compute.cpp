#include "engine/force_pass/force_compute.hpp"
#include "engine/parallel/parallel.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/parallel/huge_pages.hpp"
#include "engine/parallel/prefetch.hpp"
#include "engine/state/size_classes.hpp"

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

double ForceCompute::team_max_overlap(int team) const {
  double worst = 0.0;
  for (int t = 0; t < team; ++t)
    worst = std::max(worst, thread_result_[static_cast<std::size_t>(t)].max_overlap);
  return worst;
}

void ForceCompute::prepare(const ParticleStore& p, const PairList& pairs) {
  // Pair constants depend only on the two size classes: a 2x2 table, refreshed when the pair
  // list is rebuilt.
  if (table_build_ != pairs.builds()) {
    refresh_constants(p);
    table_build_ = pairs.builds();
  }
}

void ForceCompute::refresh_constants(const ParticleStore& p) {
  // One radius, mass and inertia per size class (docs/model.md, "Particles and flow"): the pair
  // table depends on the radii, the passes over particles read all three per class.
  classes_ = size_classes_of(p);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      constants_[a][b] =
          pair_constants(classes_.radius[a], classes_.radius[b], lubrication_, lubrication_on_);
}

ContactForce ForceCompute::contact_forces(const ParticleStore& p, const PairList& pairs,
                                          const LeesEdwardsBox& box, std::size_t k) const {
  const std::uint32_t i = pairs.first()[k], j = pairs.second()[k];
  const PairConstants& c = constants_[p.type[i] & 1][p.type[j] & 1];
  const Vec3 r = box.minimum_image(p.position[i], p.position[j]).r;
  const PairGeometry g = pair_geometry(r, norm2(r), c);
  return spring_forces(contact_, g, pairs.history()[k]);
}

namespace {

bool gathers_exceed_l2(std::size_t n) {
  return n * (3 * sizeof(Vec3) + sizeof(std::int32_t)) > l2_cache_bytes();
}

bool records_exceed_caches(std::size_t npairs) {
  return npairs * sizeof(PairSum) > 16 * l2_cache_bytes();
}

}  // namespace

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
  prepare(p, pairs);
  const std::size_t nthreads = static_cast<std::size_t>(omp_get_max_threads());
  if (thread_pair_seconds_.size() < nthreads) thread_pair_seconds_.resize(nthreads, 0.0);

  const std::size_t n = p.size();
  const bool in_team = opens_team(n);
  ranges_.update(pairs, n, in_team ? nthreads : 1);
  balance_window_.resize(ranges_.ranges());
  if (particle_sum_.size() != n) assign_on_huge_pages(particle_sum_, n, PairSum{});
  prefetch_partners_ = prefetch_ == PrefetchMode::on ||
                       (prefetch_ == PrefetchMode::automatic && gathers_exceed_l2(n));
  prefetch_records_ = prefetch_ == PrefetchMode::on ||
                      (prefetch_ == PrefetchMode::automatic && records_exceed_caches(pairs.size()));
  double max_overlap = 0.0;
  bool finite = true;
  double t1 = t0, t_opened = t0;
  // What opening->proceed() said inside the pass (asked once: a fused drift of the next step
  // writes over what it reads, in the particle pass).
  bool proceeded = true;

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
    mine.opening_seconds = mine.pair_seconds = mine.particle_seconds = 0.0;
    if (opening) {
      const double opening_from = teamed ? omp_get_wtime() : 0.0;
      opening->run(omp_get_thread_num(), omp_get_num_threads());
      if (teamed) mine.opening_seconds = omp_get_wtime() - opening_from;
      timed_wait(mine.wait_after_opening);
      const bool go = opening->proceed(omp_get_num_threads());
#pragma omp master
      {
        t_opened = omp_get_wtime();
        proceeded = go;
      }
      if (!go) {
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
    mine.pair_seconds = busy;
    // One range per thread (the whole team): the busy time is that range's.
    if (static_cast<std::size_t>(omp_get_num_threads()) == ranges_.ranges())
      balance_window_.record(me, busy);
    mine.max_overlap = thread_max_overlap;
    timed_wait(mine.wait_after_pairs);
#pragma omp master
    t1 = omp_get_wtime();
    const double particles_from = teamed ? omp_get_wtime() : 0.0;

    // ---- particle pass (engine/force_pass/particle_pass.cpp)
    // ------------------------------------------ It takes the next step's drift too (close_with)
    // unless the team's largest overlap already fails the step's health check: the state the
    // failure reports is then the step's own.
    const bool next_drift = closing_ && team_max_overlap(omp_get_num_threads()) <= closing_limit_;
    const bool thread_finite =
        particle_pass(p, pairs, box, activity, time, half_kick, detail, me,
                      static_cast<std::size_t>(omp_get_num_threads()), next_drift);
    mine.finite = thread_finite;
    if (teamed) {
      mine.done_at = omp_get_wtime();
      mine.particle_seconds = mine.done_at - particles_from;
    }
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
      if (thread_phases_.size() < static_cast<std::size_t>(team_size))
        thread_phases_.resize(static_cast<std::size_t>(team_size));
      for (int r = 0; r < team_size; ++r) {
        const ThreadResult& result = thread_result_[static_cast<std::size_t>(r)];
        const double at_end = std::max(0.0, region_to - result.done_at);
        team_waits_.after_opening += result.wait_after_opening;
        team_waits_.after_pairs += result.wait_after_pairs;
        team_waits_.at_end += at_end;
        ThreadPhases& phases = thread_phases_[static_cast<std::size_t>(r)];
        phases.opening += result.opening_seconds;
        phases.pairs += result.pair_seconds;
        phases.particles += result.particle_seconds;
        phases.wait_after_opening += result.wait_after_opening;
        phases.wait_after_pairs += result.wait_after_pairs;
        phases.wait_at_end += at_end;
      }
      team_waits_.team_seconds += team_size * (region_to - region_from);
    }
  } else {
    pass();
  }
  opening_seconds = t_opened - t0;
  opening_team = team_size;
  if (opening && !proceeded) return false;
  if (closing_) {
    closing_team_ = team_size;
    closing_taken_ = team_max_overlap(team_size) <= closing_limit_;
    closing_ = nullptr;
    closing_results_ = nullptr;
  }
  for (int r = 0; r < team_size; ++r) {
    const ThreadResult& result = thread_result_[static_cast<std::size_t>(r)];
    max_overlap = std::max(max_overlap, result.max_overlap);
    finite = finite && result.finite;
  }
  const double t2 = omp_get_wtime();
  pair_seconds += t1 - t_opened;
  reduce_seconds += t2 - t1;
  // The threads' shares of the pairs may move towards their speeds when a balance window
  // closes (engine/parallel/balance_window.hpp), from each range's median busy time in it.
  if (balance_window_.close_evaluation()) {
    ranges_.rebalance(balance_window_.typical());
    balance_window_.restart();
  }

  stats.max_overlap = max_overlap;
  stats.finite = finite;
  return true;
}

}  // namespace densa::engine
