// Run-and-tumble activity (docs/model.md, "Activity"): round(C_a N) particles, chosen once from
// the seed, each pushed by F_a e_i (less the active particles' mean F_a <e>, with
// active.zero_net_force). Time is counted in runs R = (t - t_on)/tau_p. Particle i's run k has
// the direction e_i = unit_vector(seed, i, k), uniform on the sphere. Its clock is either
//   fixed:   k_i(R) = floor(R + p_i), phase p_i uniform in [0,1) (0 if synchronous): a tumble
//            every tau_p;
//   poisson: run k lasts w_k = -ln(1 - u(seed, i, k)) persistence times from R = 0: tumbles at
//            rate 1/tau_p.
// Both are functions of the seed, the id and the time only: another thread count or a sorted
// store gives the same directions, and a checkpoint that saves the clocks resumes bitwise.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/parameters.hpp"
#include "engine/physics/tumble_clock.hpp"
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
  bool poisson() const { return poisson_; }
  bool zero_net_force() const { return zero_net_force_; }

  // (t - t_on)/tau_p: the same for every particle, so the force loop computes it once a step.
  double runs_since_start(double time) const { return (time - start_time_) / persistence_; }
  // Whether the tumble index at `time` fits its int64: |t - t_on| < 2^52 tau_p (a clock, or a
  // run, that many persistence times long is refused: Simulation::validate, read_checkpoint).
  bool counts_tumbles_at(double time) const { return std::abs(runs_since_start(time)) < 0x1p52; }

  // From the seed, the id and the time alone (the Poisson clock adds up its runs from t_on).
  std::int64_t tumble_index(std::int64_t id, double time) const;
  Vec3 direction(std::int64_t id, double time) const;

  // The direction at runs = runs_since_start(t), remembered in the particle's clock until its
  // next tumble (the force loop asks every step); at a tumble `origin` takes here(), the
  // particle's unwrapped position (the swim stress's origin, engine/observables/stress.hpp). The
  // clock only goes forward in time. Bitwise the direction of direction(id, t).
  template <class Here>
  const Vec3& run_direction(std::int64_t id, double runs, TumbleClock& clock, Vec3& origin,
                            const Here& here) const;
  // The same without changing the clock (which may be behind `runs`, not ahead).
  Vec3 direction_at(std::int64_t id, double runs, const TumbleClock& clock) const;
  // The clock of a run restored from a checkpoint: its index and (Poisson) its end.
  TumbleClock restored_clock(std::int64_t id, std::int64_t index, double run_end) const;

  // The mean direction <e> of the active particles that zero_net_force subtracts (zero
  // otherwise), set by Simulation before each force evaluation: the active force is
  // F_a (e_i - <e>).
  const Vec3& mean_direction() const { return mean_direction_; }
  void set_mean_direction(const Vec3& e) { mean_direction_ = e; }

 private:
  double fraction_ = 0.0;
  double force_ = 0.0;
  double persistence_ = 1.0;
  double start_time_ = 0.0;
  bool synchronous_ = false;
  bool poisson_ = false;
  bool zero_net_force_ = false;
  std::uint64_t seed_ = 0;
  Vec3 mean_direction_{};

  double phase_of(std::int64_t id) const;
  Vec3 direction_of_run(std::int64_t id, std::int64_t k) const;
  // Poisson: the length of run k in persistence times, and the run (k, its end) at `runs`
  // found from (k, end), which may be no run yet.
  double run_length(std::int64_t id, std::int64_t k) const;
  void poisson_run_at(std::int64_t id, double runs, std::int64_t& k, double& end) const;
  template <class Here>
  void start_run(std::int64_t id, std::int64_t k, TumbleClock& clock, Vec3& origin,
                 const Here& here) const;
};

template <class Here>
void Activity::start_run(std::int64_t id, std::int64_t k, TumbleClock& clock, Vec3& origin,
                         const Here& here) const {
  clock.index = k;
  clock.direction = direction_of_run(id, k);
  origin = here();
}

template <class Here>
inline const Vec3& Activity::run_direction(std::int64_t id, double runs, TumbleClock& clock,
                                           Vec3& origin, const Here& here) const {
  if (poisson_) {
    if (runs >= clock.run_end) {  // the run has ended (or, a default clock, none has begun)
      std::int64_t k = clock.index;
      poisson_run_at(id, runs, k, clock.run_end);
      if (k != clock.index) start_run(id, k, clock, origin, here);
    }
    return clock.direction;
  }
  // The same arithmetic as tumble_index(): bitwise the same index, so the same direction.
  if (clock.phase < 0.0) clock.phase = phase_of(id);
  const auto k = static_cast<std::int64_t>(std::floor(runs + clock.phase));
  if (k != clock.index) start_run(id, k, clock, origin, here);
  return clock.direction;
}

}  // namespace densa::engine
