// What a checkpoint whose checksum matches must still hold for the engine to step from it (a
// file written by a broken build, or crafted): each check throws the reader's "is corrupted"
// InputError naming what is wrong.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/parameters.hpp"
#include "engine/physics/activity.hpp"
#include "engine/state/particle_store.hpp"
#include "io/checkpoint.hpp"
#include "io/checkpoint_format.hpp"

namespace densa::io {

// The clock and the neighbour-build bookkeeping as stored in the payload.
struct RestoredClock {
  double time = 0.0;
  std::int64_t step = 0;
  double dt = 0.0;
  double build_time = 0.0;  // the time of the last neighbour build
  std::int64_t builds = 0;  // neighbour builds so far
  double length = 0.0;      // the box's edge
};

// The earlier processes' timings (format version 2): counts and seconds a run can go on adding
// to.
void check_restored_timings(const CheckpointReader& r, const TimingTotals& t);

// The clock, the box, the counters the run goes on incrementing and the run-and-tumble index
// the clock gives, for the config `prm`.
void check_restored_clock(const CheckpointReader& r, const engine::Parameters& prm,
                          const RestoredClock& clock, const RunState& state);

// The particles: inside the box, finite, of the config's radii, masses and inertias, not
// crossing half the box in the next step, ids a permutation, known types.
void check_restored_state(const CheckpointReader& r, const engine::Parameters& prm,
                          const engine::ParticleStore& p, double length, double dt);

// The unwrapping and the run-and-tumble clocks (format version 2): numbers the engine can go
// on from. A run index is one the clock could hold by `time` (no run, or one of at most 2^52).
void check_restored_runs(const CheckpointReader& r, const engine::Activity& activity,
                         const engine::ParticleStore& p, const std::vector<std::int64_t>& run_index,
                         const std::vector<double>& run_end, double time);

}  // namespace densa::io
