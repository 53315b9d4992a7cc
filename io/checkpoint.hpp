// checkpoint.bin (README, "Stopping and resuming"): everything needed to continue a run bitwise —
// every particle field in its current order (with the unwrapping's image counts, the non-affine
// displacement and the run-and-tumble clocks: each run's index, the Poisson clock's end of the run,
// the run's origin), the pair list with its contact history, the clock (time, step, Lees–Edwards
// offset follows from the strain), the neighbour-build bookkeeping, the analysis accumulators and
// the config as run. The random streams are counter-based (engine/physics/counter_rng.hpp): their
// whole state is the seed (in the config) and the clock.
//
// Format version 3: the layout of version 2, with the repulsion.* keys in the physics hash. A
// version 2 file (written before those keys) is read as one without the repulsion. A version 1 file
// (no unwrapping, no clocks, no active.clock or active.zero_net_force keys) is read too: its run
// continues bitwise, its unwrapped positions and non-affine displacements count from the resume,
// and its clocks start afresh (a run's swim-stress origin is where the particle was at the resume
// until its next tumble).
//
// Layout: header {magic "DENSACKP", u32 format version, u32 endianness mark 0x01020304,
// u64 physics hash, u64 payload bytes, u64 FNV-1a of the payload} then the payload. Format 2
// adds, before the frame counters, each c(r) sample of a window that can still move and the
// earlier processes' timings; format 1 files are read as having neither.
// Written to FILE.tmp, flushed, fsync'ed and renamed: a kill at any moment leaves the previous
// checkpoint intact. A run keeps two (LAMMPS's alternating restart files): the newest,
// checkpoint.bin, and the one before, checkpoint.prev.bin, renamed so only once the new one is
// complete on disk.
// Written by io/checkpoint_write.cpp, read by io/checkpoint_read.cpp (the checks of what is read:
// io/checkpoint_validation), both through io/checkpoint_format; a run directory's two
// checkpoints: io/run_checkpoint.cpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "engine/observables/velocity_correlation.hpp"
#include "engine/simulation.hpp"
#include "io/summary.hpp"

namespace densa::io {

inline constexpr std::uint32_t kCheckpointVersion = 3;

// One c(r) sample and the strain it was taken at.
struct CorrelationSample {
  double strain = 0.0;
  engine::VelocityCorrelation c;
};
// The oldest format version read.
inline constexpr std::uint32_t kOldestCheckpointVersion = 1;

// The physics hash of the header of a checkpoint of format `version` (io/config.hpp's
// physics_hash without the keys that version did not know).
std::uint64_t checkpoint_physics_hash(const engine::Parameters& p, std::uint32_t version);

// Bookkeeping of the run loop that must survive a restart.
struct RunState {
  std::int64_t vtk_frames = 0;
  std::int64_t render_frames = 0;
  // c(r) over the steady window: the sum of its samples, added in the order they were taken.
  engine::VelocityCorrelation correlation;
  // Those samples one by one, kept while the window's start follows the run's length
  // (analysis.steady_start < 0): a resume to a longer run drops the ones before its window.
  std::vector<CorrelationSample> correlation_samples;
  TimingTotals timings;  // of the processes that stepped the run up to this state
};

// Writes `file` (through FILE.tmp); with `previous` given, the file there before becomes
// `previous` once the new one is complete.
void write_checkpoint(const std::filesystem::path& file, const engine::Simulation& sim,
                      const RunState& state, const std::filesystem::path& previous = {});

struct LoadedCheckpoint {
  engine::Parameters params;
  std::unique_ptr<engine::Simulation> sim;
  RunState state;
};

// Throws InputError (exit 2) for a missing, truncated, corrupted or foreign checkpoint.
LoadedCheckpoint read_checkpoint(const std::filesystem::path& file);

// A run directory's checkpoints: DIR/checkpoint.bin and the one before it.
std::filesystem::path checkpoint_file(const std::filesystem::path& dir);
std::filesystem::path previous_checkpoint_file(const std::filesystem::path& dir);

// DIR/checkpoint.bin, or, when that is missing or cannot be read, DIR/checkpoint.prev.bin, saying
// so on `warn` (`from_previous` tells which). Throws InputError naming both when neither reads.
LoadedCheckpoint read_run_checkpoint(const std::filesystem::path& dir, std::ostream& warn,
                                     bool& from_previous);

}  // namespace densa::io
