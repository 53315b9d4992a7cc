// The SLURM job array of `densa sweep --slurm` (docs/sweeps.md, "SLURM"): one task per run still
// to do, each `densa sweep-task DIR RUN`, which runs or resumes the run and, when SLURM stops it
// (SIGTERM to the batch shell signal_seconds before the time limit, `--signal=B:TERM@`; or a
// `scancel --batch --signal=TERM`), passes the signal on, lets the run write its checkpoint and
// requeues the task, which then resumes from that checkpoint. `--requeue` also lets SLURM requeue
// the task after a node failure.
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "app/slurm_options.hpp"

namespace densa::app {

struct SlurmArray {
  std::filesystem::path densa;      // the densa binary, absolute
  std::filesystem::path sweep_dir;  // absolute
  std::vector<std::string> runs;    // task k runs runs[k]
  int threads = 1;                  // --cpus-per-task
  bool retry_failed = false;
  SlurmOptions options;
};

std::string slurm_array_script(const SlurmArray& a);

// The runs of earlier submissions (DIR/slurm/submissions.json) whose tasks squeue still lists
// (pending, running, requeued...). Jobs squeue no longer knows are taken as over.
std::set<std::string> queued_runs(const std::filesystem::path& sweep_dir);

// `sbatch --parsable SCRIPT`: the job id. InputError naming sbatch's exit and message.
std::string submit_script(const std::filesystem::path& script);

// Appends the submission to DIR/slurm/submissions.json.
void record_submission(const std::filesystem::path& sweep_dir, const std::string& job_id,
                       const std::filesystem::path& script, const std::vector<std::string>& runs);

// The next free DIR/slurm/array_<k>.sh.
std::filesystem::path next_script_path(const std::filesystem::path& sweep_dir);

}  // namespace densa::app
