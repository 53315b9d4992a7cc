// Run-and-tumble activity (SPEC §1 item 4): round(C_a N) particles, chosen once from the seed,
// each pushed by F_a e_i; e_i is uniform on the sphere and redrawn every tau_p. Particle i's
// clock has phase p_i (uniform in [0,1) or 0 if synchronous), so its tumble index at time t is
//   k_i(t) = floor((t - t_on)/tau_p + p_i),
// and e_i = unit_vector(seed, i, k_i). Stateless: a restart or another thread count gives the
// same directions.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/parameters.hpp"
#include "engine/tumble_clock.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

class Activity {
 public:
  Activity() = default;
  Activity(const ActiveParams& p, std::uint64_t seed, double shear_rate);

  // Marks the active particles (by id) in `active`, size N.
  std::vector<std::uint8_t> choose_active(std::size_t n) const;

  bool enabled() const { return force_ > 0.0 && fraction_ > 0.0; }
  bool on_at(double time) const { return enabled() && time >= start_time_; }
  double force() const { return force_; }
  double start_time() const { return start_time_; }
  std::int64_t tumble_index(std::int64_t id, double time) const;
  Vec3 direction(std::int64_t id, double time) const;

  // (t - t_on)/tau_p: the same for every particle, so the force loop computes it once a step.
  double runs_since_start(double time) const { return (time - start_time_) / persistence_; }
  // Whether the tumble index at `time` fits its int64: |t - t_on| < 2^52 tau_p (a clock, or a
  // run, that many persistence times long is refused: Simulation::validate, read_checkpoint).
  bool counts_tumbles_at(double time) const { return std::abs(runs_since_start(time)) < 0x1p52; }
  // The same direction at runs = runs_since_start(t), remembered in the particle's clock until
  // its next tumble (the force loop asks every step; the direction changes every tau_p).
  // Bitwise identical to direction(id, t).
  const Vec3& run_direction(std::int64_t id, double runs, TumbleClock& clock) const;

 private:
  double fraction_ = 0.0;
  double force_ = 0.0;
  double persistence_ = 1.0;
  double start_time_ = 0.0;
  bool synchronous_ = false;
  std::uint64_t seed_ = 0;

  double phase_of(std::int64_t id) const;
  void start_run(std::int64_t id, std::int64_t k, TumbleClock& clock) const;
};

inline const Vec3& Activity::run_direction(std::int64_t id, double runs, TumbleClock& clock) const {
  // The same arithmetic as tumble_index(): bitwise the same index, so the same direction.
  if (clock.phase < 0.0) clock.phase = phase_of(id);
  const auto k = static_cast<std::int64_t>(std::floor(runs + clock.phase));
  if (k != clock.index) start_run(id, k, clock);
  return clock.direction;
}

}  // namespace densa::engine
