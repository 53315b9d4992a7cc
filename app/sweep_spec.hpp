// The sweep file of `densa sweep` (docs/sweeps.md): a base config and what varies.
//
//   [sweep]
//   base = "../passive.toml"      # relative to the sweep file
//   replicas = 2                  # system.seed = 1..K for every state point
//   from = "jammed_run"           # optional: every run starts from this run's checkpoint
//   [sweep.set]                   # fixed overrides of the base
//   "shear.strain" = 3.0
//   [sweep.grid]                  # Cartesian product of these axes
//   "system.phi" = [0.53, 0.56]
//   "active.force" = { from = 0.1, to = 10.0, num = 5, log = true }
//   [[sweep.zip]]                 # axes of equal length varied together: one axis of the grid
//   "active.fraction" = [0.1, 0.3]
//   "active.persistence" = { from = 0.5, to = 1.0, step = 0.5 }
//   [[sweep.point]]               # explicit state points, next to the grid's
//   "system.phi" = 0.58
//   [sweep.slurm]                 # app/slurm_options.hpp
//
// Every run's config is built as `densa run BASE --set ...` would build it and validated the
// same way before anything is created: errors name the key, the file and the line.
// The reading goes in steps, each in a file of its own: the TOML of the file (sweep_toml), the
// values of an axis (sweep_axis), the grid (sweep_grid), [sweep.slurm] (sweep_slurm_table), the
// runs (sweep_runs) and their directory names (sweep_run_name).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "app/slurm_options.hpp"
#include "engine/parameters.hpp"

namespace densa::app {

// One value given to one config key by the sweep file.
struct SweepValue {
  std::string key;    // "system.phi"
  std::string toml;   // the value as TOML text: "0.56", "[1.0, 1.4]", "\"random\""
  std::string label;  // the value as it appears in a directory name: "0.56"
  int line = 0;       // line of the sweep file that gives it
};

struct SweepRun {
  std::string dir;                 // directory name inside the sweep directory
  std::vector<SweepValue> varied;  // the values of the varied keys this run sets
  std::int64_t seed = 1;           // system.seed of the run
  std::filesystem::path from;      // checkpoint to start from (empty: a fresh packing)
  engine::Parameters params;       // the full config, output.dir = dir
  std::string config_toml;         // params as config.toml text
  std::uint64_t config_hash = 0;   // FNV-1a of config_toml (the run's identity)
};

struct SweepSpec {
  std::filesystem::path file;            // the sweep file, absolute
  std::filesystem::path base;            // the base config, absolute
  std::vector<std::string> varied_keys;  // keys varied by grid, zip or points (file order)
  std::int64_t replicas = 0;             // 0: no `replicas` key (the seed comes from the config)
  std::vector<SweepRun> runs;
  SlurmOptions slurm;
};

// Throws InputError (exit 2) for anything the sweep file or a run's config gets wrong.
SweepSpec load_sweep(const std::filesystem::path& file);

}  // namespace densa::app
