#include "engine/force_pass/drift.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/parallel/prefetch.hpp"

namespace densa::engine {

namespace {
// How many particles ahead the drift asks for the positions it will write (several threads).
constexpr std::size_t kPositionsAhead = 8;
}  // namespace

Drift::Drift(ParticleStore& particles, const PairRanges& ranges, const SizeClasses& classes,
             const LeesEdwardsBox& box, double dt, double shear_rate,
             std::vector<ThreadResult>& results, std::function<bool(double)> needs_rebuild)
    : p_(particles),
      ranges_(ranges),
      kernel_(kernel(particles, classes, box, dt, shear_rate)),
      results_(results),
      needs_rebuild_(std::move(needs_rebuild)) {}

DriftKernel Drift::kernel(ParticleStore& p, const SizeClasses& classes, const LeesEdwardsBox& box,
                          double dt, double shear_rate) {
  DriftKernel k;
  k.position = p.position.data();
  k.velocity = p.velocity.data();
  k.omega = p.omega.data();
  k.displacement = p.displacement.data();
  k.image = p.image.data();
  k.force = p.force.data();
  k.torque = p.torque.data();
  k.type = p.type.data();
  k.box = box;
  k.dt = dt;
  k.rate = shear_rate;
  // The kicks' factors dt/2m and dt/2I per size class (SizeClasses).
  const double half = 0.5 * dt;
  for (int c = 0; c < 2; ++c) {
    k.kick_of[c] = half / classes.mass[c];
    k.spin_kick_of[c] = half / classes.inertia[c];
  }
  return k;
}

void Drift::run(int thread, int team) {
  const std::size_t n = p_.size();
  const DriftKernel drift = kernel_;  // a local copy: its fields stay in registers
  Vec3* position = drift.position;
  double disp2 = 0.0;
  bool ok = true;
  const auto me = static_cast<std::size_t>(thread), size = static_cast<std::size_t>(team);
  // Each thread drifts the particles it finishes in the force pass (PairRanges; those of the
  // last pass unless the shares moved): it wrote their forces and velocities, and its pair
  // pass reads them first, so they stay in its cache (docs/performance.md: +3-5 % on 2
  // threads at N = 10^4). Particles are independent here: any split gives the same bits.
  if (ranges_.ranges() > 1 && ranges_.particle_end(ranges_.ranges() - 1) == n) {
    for (std::size_t r = me; r < ranges_.ranges(); r += size)
      for (std::size_t i = ranges_.particle_begin(r); i < ranges_.particle_end(r); ++i) {
        // The other thread read the positions near the seams as partners in the last pair
        // pass: their lines are asked back a few particles ahead of the stores (2 threads,
        // measured per trial: +1-2.5 % at N = 10^3 and 10^4; docs/performance.md).
        if (i + kPositionsAhead < n) prefetch_for_write(position + i + kPositionsAhead);
        drift(i, disp2, ok);
      }
  } else {
    for (std::size_t i = n * me / size; i < n * (me + 1) / size; ++i) drift(i, disp2, ok);
  }
  results_[me].max_disp2 = disp2;
  results_[me].finite = ok;
}

bool Drift::proceed(int team) const {
  const ThreadResult all = combined(team);
  return all.finite && !needs_rebuild_(all.max_disp2);
}

Drift::ThreadResult Drift::combined(int team) const { return combined(results_, team); }

Drift::ThreadResult Drift::combined(const std::vector<ThreadResult>& results, int team) {
  ThreadResult all;
  for (int t = 0; t < team; ++t) {
    all.max_disp2 = std::max(all.max_disp2, results[static_cast<std::size_t>(t)].max_disp2);
    all.finite = all.finite && results[static_cast<std::size_t>(t)].finite;
  }
  return all;
}

}  // namespace densa::engine
