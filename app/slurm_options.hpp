// What a SLURM job array of a sweep asks the scheduler for: the sweep file's [sweep.slurm] table,
// overridden by `densa sweep --slurm`'s options (docs/sweeps.md, "SLURM").
#pragma once

#include <string>
#include <vector>

namespace densa::app {

struct SlurmOptions {
  std::string partition;           // #SBATCH --partition (empty: the cluster's default)
  std::string time;                // #SBATCH --time, e.g. "04:00:00" (empty: the default)
  std::string account;             // #SBATCH --account
  std::string job_name;            // #SBATCH --job-name (empty: "densa-<sweep directory>")
  std::vector<std::string> extra;  // further #SBATCH lines' options, e.g. "--mem=2G"
  int signal_seconds = 120;        // SIGTERM this long before the time limit (--signal=B:TERM@)
  int max_parallel = 0;            // at most this many tasks at once (--array=...%N; 0: no cap)
};

}  // namespace densa::app
