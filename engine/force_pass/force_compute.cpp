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
    : contact_{p.contact.kn, p.contact.kt, p.contact.friction,
               p.contact.friction_model == "critical_load" ? p.contact.critical_load : 0.0},
      lubrication_{p.fluid.viscosity, p.lubrication.h_cut, p.lubrication.h_min},
      repulsion_(engine::repulsion_model(p)),
      lubrication_on_(p.lubrication.enabled),
      prefetch_(prefetch_mode_from(p.run.prefetch)),
      viscosity_(p.fluid.viscosity) {}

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
      constants_[a][b] = pair_constants(classes_.radius[a], classes_.radius[b], lubrication_,
                                        lubrication_on_, repulsion_);
}

ContactForce ForceCompute::contact_forces(const ParticleStore& p, const PairList& pairs,
                                          const LeesEdwardsBox& box, std::size_t k) const {
  const std::uint32_t i = pairs.first()[k], j = pairs.second()[k];
  const PairConstants& c = constants_[p.type[i] & 1][p.type[j] & 1];
  const Vec3 r = box.minimum_image(p.position[i], p.position[j]).r;
  const PairGeometry g = pair_geometry(r, norm2(r), c);
  return spring_forces(contact_, g, pairs.history()[k]);
}

Vec3 ForceCompute::repulsion_force(const ParticleStore& p, const PairList& pairs,
                                   const LeesEdwardsBox& box, std::size_t k) const {
  const std::uint32_t i = pairs.first()[k], j = pairs.second()[k];
  const PairConstants& c = constants_[p.type[i] & 1][p.type[j] & 1];
  const Vec3 r = box.minimum_image(p.position[i], p.position[j]).r;
  const PairGeometry g = pair_geometry(r, norm2(r), c);
  return repulsion_magnitude(c.repulsion_amplitude, repulsion_.length, g.h) * g.n;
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

// One evaluation's arguments and what its master thread notes for the timers, as every thread
// of its pass reads them.
struct ForceCompute::Evaluation {
  Opening* opening;
  ParticleStore& p;
  PairList& pairs;
  const LeesEdwardsBox& box;
  const Activity& activity;
  double time, dt, half_kick;
  bool detail;
  double t_begin = 0.0, t_opened = 0.0, t_pairs_done = 0.0;
  // What opening->proceed() said inside the pass (asked once: a fused drift of the next step
  // writes over what it reads, in the particle pass).
  bool proceeded = true;
};

bool ForceCompute::evaluate(Opening* opening, ForceStats& stats, ParticleStore& p, PairList& pairs,
                            const LeesEdwardsBox& box, const Activity& activity, double time,
                            double dt, double half_kick, bool detail) {
  Evaluation e{opening, p, pairs, box, activity, time, dt, half_kick, detail};
  e.t_begin = e.t_opened = e.t_pairs_done = omp_get_wtime();
  const bool in_team = begin_evaluation(e);
  int team_size = 1;
  if (in_team) {
    team_size = run_team(e);
  } else {
    thread_pass(e);
  }
  timing_.set_opening(e.t_opened - e.t_begin, team_size);
  if (opening && !e.proceeded) return false;
  end_evaluation(e, stats, team_size);
  return true;
}

// The sizes, the threads' pair ranges and what to prefetch, for this evaluation. True when the
// pass runs in a team (opens_team).
bool ForceCompute::begin_evaluation(const Evaluation& e) {
  pair_forces_.resize(e.pairs.size(), e.detail);
  prepare(e.p, e.pairs);
  const std::size_t nthreads = static_cast<std::size_t>(omp_get_max_threads());
  timing_.reserve(nthreads);
  if (thread_result_.size() < nthreads) thread_result_.resize(nthreads);
  const std::size_t n = e.p.size();
  const bool in_team = opens_team(n);
  ranges_.update(e.pairs, n, in_team ? nthreads : 1);
  balance_window_.resize(ranges_.ranges());
  if (particle_sum_.size() != n) assign_on_huge_pages(particle_sum_, n, PairSum{});
  prefetch_.choose(n, e.pairs.size());
  return in_team;
}

// The pass in one parallel region; then each thread's waits and phases into the team's totals.
// Returns the team's size.
int ForceCompute::run_team(Evaluation& e) {
  int team_size = 1;
  const double region_from = omp_get_wtime();
#pragma omp parallel
  {
#pragma omp master
    team_size = omp_get_num_threads();
    thread_pass(e);
  }
  const double region_to = omp_get_wtime();
  if (team_size > 1)
    timing_.record_team(team_size, region_to - region_from, region_to,
                        [&](int r) -> const ThreadTimes& {
                          return thread_result_[static_cast<std::size_t>(r)].times;
                        });
  return team_size;
}

// The team's barrier; the wait is timed in a team only (a thread alone never waits).
void ForceCompute::wait_for_team(double& waited) {
  const bool teamed = omp_get_num_threads() > 1;
  const double from = teamed ? omp_get_wtime() : 0.0;
  barrier_.wait(omp_get_num_threads());
  if (teamed) waited = omp_get_wtime() - from;
}

// The pass, as each thread of the team (or the caller alone, without a region) runs it: the
// opening, the pair pass, a barrier, the particle pass.
void ForceCompute::thread_pass(Evaluation& e) {
  const auto me = static_cast<std::size_t>(omp_get_thread_num());
  ThreadResult& mine = thread_result_[me];
  const bool teamed = omp_get_num_threads() > 1;
  ThreadTimes& times = mine.times;
  times = ThreadTimes{};
  if (e.opening && !run_opening(e, mine)) {
    if (teamed) times.done_at = omp_get_wtime();
    return;
  }
  run_pair_pass(e, mine);
  wait_for_team(times.wait_after_pairs);
#pragma omp master
  e.t_pairs_done = omp_get_wtime();
  const double particles_from = teamed ? omp_get_wtime() : 0.0;
  // The particle pass (engine/force_pass/particle_pass.cpp) takes the next step's drift too
  // (fused_drift_) unless the team's largest overlap already fails the step's health check: the
  // state the failure reports is then the step's own.
  const bool next_drift = fused_drift_.takes(team_max_overlap(omp_get_num_threads()));
  mine.finite = particle_pass(e.p, e.pairs, e.box, e.activity, e.time, e.half_kick, e.detail, me,
                              static_cast<std::size_t>(omp_get_num_threads()), next_drift);
  if (teamed) {
    times.done_at = omp_get_wtime();
    times.particles = times.done_at - particles_from;
  }
}

// The opening on this thread, then the barrier after it: whether the pass goes on (the same
// answer on every thread).
bool ForceCompute::run_opening(Evaluation& e, ThreadResult& mine) {
  const bool teamed = omp_get_num_threads() > 1;
  const double opening_from = teamed ? omp_get_wtime() : 0.0;
  e.opening->run(omp_get_thread_num(), omp_get_num_threads());
  if (teamed) mine.times.opening = omp_get_wtime() - opening_from;
  wait_for_team(mine.times.wait_after_opening);
  const bool go = e.opening->proceed(omp_get_num_threads());
#pragma omp master
  {
    e.t_opened = omp_get_wtime();
    e.proceeded = go;
  }
  return go;
}

// This thread's share of the pair pass, in the variant of (lubrication, detail, repulsion); its
// busy time for the load imbalance and the balance window.
void ForceCompute::run_pair_pass(Evaluation& e, ThreadResult& mine) {
  const auto me = static_cast<std::size_t>(omp_get_thread_num());
  double thread_max_overlap = 0.0;
  const double busy_from = omp_get_wtime();
  using PairPass =
      void (ForceCompute::*)(ParticleStore&, PairList&, const LeesEdwardsBox&, double, double&);
  // [4 lubrication + 2 detail + repulsion]
  static constexpr PairPass kPairPasses[8] = {
      &ForceCompute::pair_pass<false, false, false>, &ForceCompute::pair_pass<false, false, true>,
      &ForceCompute::pair_pass<false, true, false>,  &ForceCompute::pair_pass<false, true, true>,
      &ForceCompute::pair_pass<true, false, false>,  &ForceCompute::pair_pass<true, false, true>,
      &ForceCompute::pair_pass<true, true, false>,   &ForceCompute::pair_pass<true, true, true>};
  const int variant = 4 * lubrication_on_ + 2 * e.detail + repulsion_.on();
  (this->*kPairPasses[variant])(e.p, e.pairs, e.box, e.dt, thread_max_overlap);
  const double busy = omp_get_wtime() - busy_from;
  timing_.add_pair_busy(me, busy);
  mine.times.pairs = busy;
  // One range per thread (the whole team): the busy time is that range's.
  if (static_cast<std::size_t>(omp_get_num_threads()) == ranges_.ranges())
    balance_window_.record(me, busy);
  mine.max_overlap = thread_max_overlap;
}

// After the pass: the fused drift's outcome, the team's health, the timers and, when a balance
// window closes, the threads' new shares of the pairs.
void ForceCompute::end_evaluation(const Evaluation& e, ForceStats& stats, int team) {
  if (fused_drift_.armed()) fused_drift_.finish(team, team_max_overlap(team));
  double max_overlap = 0.0;
  bool finite = true;
  for (int r = 0; r < team; ++r) {
    const ThreadResult& result = thread_result_[static_cast<std::size_t>(r)];
    max_overlap = std::max(max_overlap, result.max_overlap);
    finite = finite && result.finite;
  }
  const double t_end = omp_get_wtime();
  timing_.add_seconds(e.t_pairs_done - e.t_opened, t_end - e.t_pairs_done);
  // The shares may move towards the threads' speeds when a balance window closes
  // (engine/parallel/balance_window.hpp), from each range's median busy time in it.
  if (balance_window_.close_evaluation()) {
    ranges_.rebalance(balance_window_.typical());
    balance_window_.restart();
  }
  stats.max_overlap = max_overlap;
  stats.finite = finite;
}

}  // namespace densa::engine
