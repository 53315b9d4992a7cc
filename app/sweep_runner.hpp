// `densa sweep SWEEP.toml`: runs every run of a sweep that is not done, J processes of T threads
// at a time on this machine (or submits them as a SLURM job array, app/slurm_script.hpp); and
// `densa sweep-task DIR RUN`, one run of a sweep directory (what each SLURM task runs).
// Rerunning either is safe at any moment: done runs are skipped, interrupted ones resumed from
// their checkpoint (or started over when they have none), failed ones rerun only when asked.
#pragma once

#include <string>
#include <vector>

#include "app/run_status.hpp"
#include "app/slurm_options.hpp"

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

struct SweepTaskArgs {
  std::string dir;
  std::string run;
  int threads = 1;
  bool requeue = false;  // inside SLURM: requeue the task when it was stopped
  bool retry_failed = false;
};

int sweep_command(const SweepArgs& args);
int sweep_task_command(const SweepTaskArgs& args);

// One thread per process: two 1-thread runs side by side give more state points per hour on
// 2 cores than one 2-thread run (docs/sweeps.md, measured with bench/sweep_throughput.sh).
inline constexpr int kDefaultSweepThreads = 1;

enum class RunAction { skip_done, skip_running, skip_failed, start, start_over, resume };

// What a sweep does with a run in state `s`. config_changed: the run's directory holds a run of
// another config (the sweep was taken over with --force).
RunAction plan_action(const RunStatus& s, bool retry_failed, bool config_changed);
const char* action_name(RunAction a);

// The `densa` arguments that carry out `a` (start, start_over or resume) on run directory `dir`
// (relative to the sweep directory, the child's working directory).
std::vector<std::string> child_args(const std::string& dir, const std::string& from, RunAction a,
                                    int threads);

}  // namespace densa::app
