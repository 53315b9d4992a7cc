#include "engine/activity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "engine/counter_rng.hpp"

namespace densa::engine {

Activity::Activity(const ActiveParams& p, std::uint64_t seed, double shear_rate)
    : fraction_(p.fraction),
      force_(p.force),
      persistence_(p.persistence),
      start_time_(shear_rate > 0.0 ? p.start_strain / shear_rate : p.start_strain),
      synchronous_(p.phase == "synchronous"),
      seed_(seed) {}

std::vector<std::uint8_t> Activity::choose_active(std::size_t n) const {
  std::vector<std::uint8_t> active(n, 0);
  const auto count = static_cast<std::size_t>(std::llround(fraction_ * static_cast<double>(n)));
  if (count == 0) return active;
  // The `count` ids with the smallest hash: a uniformly random subset, fixed by the seed.
  std::vector<std::uint64_t> key(n);
  std::vector<std::size_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0);
  for (std::size_t i = 0; i < n; ++i) key[i] = counter_hash(seed_, RngStream::active_set, i, 0);
  std::partial_sort(
      ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(std::min(count, n)), ids.end(),
      [&](std::size_t a, std::size_t b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
  for (std::size_t k = 0; k < std::min(count, n); ++k) active[ids[k]] = 1;
  return active;
}

double Activity::phase_of(std::int64_t id) const {
  return synchronous_ ? 0.0
                      : counter_uniform(seed_, RngStream::phase, static_cast<std::uint64_t>(id), 0);
}

std::int64_t Activity::tumble_index(std::int64_t id, double time) const {
  return static_cast<std::int64_t>(std::floor(runs_since_start(time) + phase_of(id)));
}

Vec3 Activity::direction(std::int64_t id, double time) const {
  const std::int64_t k = tumble_index(id, time);
  return counter_unit_vector(seed_, RngStream::direction, static_cast<std::uint64_t>(id),
                             static_cast<std::uint64_t>(k));
}

void Activity::start_run(std::int64_t id, std::int64_t k, TumbleClock& clock) const {
  clock.index = k;
  clock.direction = counter_unit_vector(seed_, RngStream::direction, static_cast<std::uint64_t>(id),
                                        static_cast<std::uint64_t>(k));
}

}  // namespace densa::engine
