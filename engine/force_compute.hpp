// Evaluates every force of SPEC §1 for the current positions and (half-step) velocities:
// 1. pair pass, in parallel over pairs, into PairForces (lubrication, contact + history);
// 2. particle pass, in parallel over particles: each sums its own pairs in a fixed order,
//    then adds its one-body forces (Stokes drag, activity).
// No atomics: the result is bitwise the same for any thread count.
#pragma once

#include <cstdint>

#include "engine/activity.hpp"
#include "engine/lees_edwards_box.hpp"
#include "engine/pair_forces.hpp"
#include "engine/pair_kernels.hpp"
#include "engine/pair_list.hpp"
#include "engine/parameters.hpp"
#include "engine/particle_store.hpp"

namespace densa::engine {

struct ForceStats {
  double max_overlap = 0.0;  // max delta / a' over contacts
  std::int64_t worst_pair = -1;
  bool finite = true;
};

class ForceCompute {
 public:
  ForceCompute() = default;
  explicit ForceCompute(const Parameters& p);

  ForceStats compute(ParticleStore& particles, PairList& pairs, const LeesEdwardsBox& box,
                     const Activity& activity, double time, double dt);

  const PairForces& pair_forces() const { return pair_forces_; }
  const ContactModel& contact_model() const { return contact_; }
  const LubricationModel& lubrication_model() const { return lubrication_; }
  bool lubrication_enabled() const { return lubrication_on_; }
  double drag_coefficient(double radius) const;             // 6 pi eta a
  double rotational_drag_coefficient(double radius) const;  // 8 pi eta a^3

  // Busy time of the slowest thread over the mean, minus 1, in the pair pass (0: balanced).
  double pair_load_imbalance() const;

  double pair_seconds = 0.0;
  double reduce_seconds = 0.0;

 private:
  ContactModel contact_;
  LubricationModel lubrication_;
  bool lubrication_on_ = true;
  double viscosity_ = 0.1;
  PairForces pair_forces_;
  double squeeze_pref_[2][2] = {{0, 0}, {0, 0}};
  double shear_pref_[2][2] = {{0, 0}, {0, 0}};
  std::int64_t table_build_ = -1;
  std::vector<double> thread_pair_seconds_;
};

}  // namespace densa::engine
