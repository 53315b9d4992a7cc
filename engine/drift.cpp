#include "engine/drift.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/prefetch.hpp"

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
      classes_(classes),
      box_(box),
      half_(0.5 * dt),
      dt_(dt),
      rate_(shear_rate),
      results_(results),
      needs_rebuild_(std::move(needs_rebuild)) {}

void Drift::run(int thread, int team) {
  const std::size_t n = p_.size();
  Vec3* position = p_.position.data();
  Vec3* velocity = p_.velocity.data();
  Vec3* omega = p_.omega.data();
  Vec3* displacement = p_.displacement.data();
  const Vec3* force = p_.force.data();
  const Vec3* torque = p_.torque.data();
  const std::int32_t* type = p_.type.data();
  const LeesEdwardsBox box = box_;
  const double dt = dt_, rate = rate_;
  // The kicks' factors dt/2m and dt/2I per size class (SizeClasses).
  const double kick_of[2] = {half_ / classes_.mass[0], half_ / classes_.mass[1]};
  const double spin_kick_of[2] = {half_ / classes_.inertia[0], half_ / classes_.inertia[1]};
  double disp2 = 0.0;
  bool ok = true;
  auto drift = [&](std::size_t i) __attribute__((always_inline)) {
    const int cls = type[i] & 1;
    velocity[i] += kick_of[cls] * force[i];
    omega[i] += spin_kick_of[cls] * torque[i];
    // Non-affine displacement (for the skin criterion): (u - rate y x) dt.
    Vec3 na = velocity[i];
    na.x -= rate * position[i].y;
    displacement[i] += dt * na;
    disp2 = std::max(disp2, norm2(displacement[i]));
    position[i] += dt * velocity[i];
    box.wrap(position[i], velocity[i]);
    const Vec3 r = position[i], u = velocity[i];
    ok &= std::isfinite(r.x + r.y + r.z + u.x + u.y + u.z);  // no branch: & not &&
  };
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
        drift(i);
      }
  } else {
    for (std::size_t i = n * me / size; i < n * (me + 1) / size; ++i) drift(i);
  }
  results_[me].max_disp2 = disp2;
  results_[me].finite = ok;
}

bool Drift::proceed(int team) const {
  const ThreadResult all = combined(team);
  return all.finite && !needs_rebuild_(all.max_disp2);
}

Drift::ThreadResult Drift::combined(int team) const {
  ThreadResult all;
  for (int t = 0; t < team; ++t) {
    all.max_disp2 = std::max(all.max_disp2, results_[static_cast<std::size_t>(t)].max_disp2);
    all.finite = all.finite && results_[static_cast<std::size_t>(t)].finite;
  }
  return all;
}

}  // namespace densa::engine
