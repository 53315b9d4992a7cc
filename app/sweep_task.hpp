// `densa sweep-task DIR RUN`: one run of a sweep directory, what each task of a SLURM job array
// runs (app/slurm_script.hpp). It does with the run what `densa sweep` would (app/run_action.hpp:
// skip it when done, start it, start it over or resume it) in a child process, passes a stop
// signal on to it, records its end, and asks SLURM to requeue the task when the run was stopped
// before its end (--requeue).
#pragma once

#include <string>

namespace densa::app {

struct SweepTaskArgs {
  std::string dir;
  std::string run;
  int threads = 1;
  bool requeue = false;  // inside SLURM: requeue the task when it was stopped
  bool retry_failed = false;
};

// The run's exit code (0, 3, 4, ...; 128 + N when killed by signal N); 2 when another process
// runs it.
int sweep_task_command(const SweepTaskArgs& args);

}  // namespace densa::app
