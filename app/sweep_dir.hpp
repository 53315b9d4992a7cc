// The sweep directory of `densa sweep` (docs/sweeps.md):
//   DIR/sweep.json       the manifest: every run, its varied values, seed, directory and
//                        config hash; what `densa collect` and the SLURM tasks read
//   DIR/sweep.lock       held by the `densa sweep` process that runs or submits the sweep
//   DIR/<run>/config.toml, DIR/<run>/densa.log and the run's own outputs
//   DIR/slurm/           job scripts, submissions.json and the tasks' SLURM output
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/sweep_spec.hpp"

namespace densa::app {

nlohmann::json sweep_manifest(const SweepSpec& spec);

// DIR/sweep.json, or nullopt when there is none; InputError when it is not a manifest.
std::optional<nlohmann::json> read_manifest(const std::filesystem::path& dir);

// Why the manifest `old` describes another sweep than `now` (empty: the same runs with the
// same configs).
std::string manifest_difference(const nlohmann::json& old, const nlohmann::json& now);

// The manifest `old` of directory `dir`, with each run's config hash replaced by this sweep's
// where the hashes differ but the run's config.toml there reads as the same parameters: a config
// written by a densa that had fewer keys (config.toml lists every key), whose runs are those of
// this sweep with the new keys at their defaults, the physics they ran.
nlohmann::json with_recognised_configs(nlohmann::json old, const SweepSpec& spec,
                                       const std::filesystem::path& dir);

// The config hash the manifest records for run `dir` (nullopt: not in it).
std::optional<std::uint64_t> manifest_hash(const nlohmann::json& manifest, const std::string& dir);

// Held while one `densa sweep` runs or submits a sweep: a second one on the same directory is
// refused (InputError naming the holder); a stale lock (dead pid on this host) is taken over
// with a warning.
class SweepLock {
 public:
  explicit SweepLock(const std::filesystem::path& dir);
  ~SweepLock();
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  std::filesystem::path file_;
};

// Creates the run's directory DIR/<run.dir> and writes its config.toml when `rewrite` or when it
// has none (a run writes its config as run, with its thread count, over it when it starts).
void prepare_run_dir(const SweepRun& run, const std::filesystem::path& dir, bool rewrite);

std::string hex64(std::uint64_t v);

}  // namespace densa::app
