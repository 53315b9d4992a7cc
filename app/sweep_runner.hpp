// `densa sweep SWEEP.toml`: runs every run of a sweep that is not done, J processes of T threads
// at a time on this machine (app/sweep_pool.hpp), or submits them as a SLURM job array
// (app/slurm_script.hpp; each task runs `densa sweep-task`, app/sweep_task.hpp). Rerunning it is
// safe at any moment: done runs are skipped, interrupted ones resumed from their checkpoint (or
// started over when they have none), failed ones rerun only when asked (app/run_action.hpp).
#pragma once

#include <string>
#include <vector>

namespace densa::app {

struct SweepArgs {
  std::string file;
  std::string out;  // empty: next to the sweep file, named after it
  int jobs = 0;     // 0: the CPUs available divided by the threads
  int threads = 0;  // 0: the default (docs/sweeps.md, "How many processes, how many threads")
  bool slurm = false;
  bool dry_run = false;
  bool retry_failed = false;
  bool force = false;
  // --partition, --time, --account, --sbatch (repeatable), --signal-seconds: over the file's
  // [sweep.slurm]
  std::string partition, time, account;
  std::vector<std::string> sbatch_extra;
  int signal_seconds = 0;
};

int sweep_command(const SweepArgs& args);

// One thread per process: two 1-thread runs side by side give more state points per hour on
// 2 cores than one 2-thread run (docs/sweeps.md, measured with bench/sweep_throughput.sh).
inline constexpr int kDefaultSweepThreads = 1;

}  // namespace densa::app
