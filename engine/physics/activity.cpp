#include "engine/physics/activity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "engine/physics/counter_rng.hpp"

namespace densa::engine {

Activity::Activity(const ActiveParams& p, std::uint64_t seed, double shear_rate)
    : fraction_(p.fraction),
      force_(p.force),
      persistence_(p.persistence),
      start_time_(shear_rate > 0.0 ? p.start_strain / shear_rate : p.start_strain),
      synchronous_(p.phase == "synchronous"),
      poisson_(p.clock == "poisson"),
      zero_net_force_(p.zero_net_force),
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

Vec3 Activity::direction_of_run(std::int64_t id, std::int64_t k) const {
  return counter_unit_vector(seed_, RngStream::direction, static_cast<std::uint64_t>(id),
                             static_cast<std::uint64_t>(k));
}

double Activity::run_length(std::int64_t id, std::int64_t k) const {
  // An exponential waiting time of mean 1: -ln(1 - u), u uniform in [0, 1).
  return -std::log1p(-counter_uniform(seed_, RngStream::run_length, static_cast<std::uint64_t>(id),
                                      static_cast<std::uint64_t>(k)));
}

void Activity::poisson_run_at(std::int64_t id, double runs, std::int64_t& k, double& end) const {
  if (k == TumbleClock::kNoRun) {  // run 0 begins at t_on
    k = 0;
    end = run_length(id, 0);
  }
  while (runs >= end) end += run_length(id, ++k);
}

std::int64_t Activity::tumble_index(std::int64_t id, double time) const {
  const double runs = runs_since_start(time);
  if (poisson_) {
    std::int64_t k = TumbleClock::kNoRun;
    double end = 0.0;
    poisson_run_at(id, runs, k, end);
    return k;
  }
  return static_cast<std::int64_t>(std::floor(runs + phase_of(id)));
}

Vec3 Activity::direction(std::int64_t id, double time) const {
  return direction_of_run(id, tumble_index(id, time));
}

Vec3 Activity::direction_at(std::int64_t id, double runs, const TumbleClock& clock) const {
  std::int64_t k = clock.index;
  if (poisson_) {
    double end = clock.run_end;
    if (runs >= end) poisson_run_at(id, runs, k, end);
  } else {
    const double phase = clock.phase >= 0.0 ? clock.phase : phase_of(id);
    k = static_cast<std::int64_t>(std::floor(runs + phase));
  }
  return k == clock.index ? clock.direction : direction_of_run(id, k);
}

TumbleClock Activity::restored_clock(std::int64_t id, std::int64_t index, double run_end) const {
  TumbleClock c;
  if (index == TumbleClock::kNoRun) return c;
  c.index = index;
  c.run_end = poisson_ ? run_end : 0.0;
  c.direction = direction_of_run(id, index);
  return c;
}

}  // namespace densa::engine
