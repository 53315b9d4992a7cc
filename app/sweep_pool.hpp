// The local pool of `densa sweep`: J child processes of T threads at a time on this machine
// (app/child_process.hpp), a progress line on a terminal (done, running, failed, queued, ETA),
// plain lines otherwise; each run's end recorded in its directory (app/run_status.hpp). A stop
// signal (app/sweep_stop_signals.hpp) is passed on to the running children; the runs not
// started are left for the next `densa sweep`.
#pragma once

#include <cstddef>
#include <deque>
#include <filesystem>
#include <vector>

#include "app/run_action.hpp"
#include "app/run_status.hpp"
#include "app/sweep_spec.hpp"

namespace densa::app {

// A run of the sweep (its index in SweepSpec::runs), what to do with it, and its state as found.
struct PlannedRun {
  std::size_t run;
  RunAction action;
  RunStatus status;
};

// Runs `queue` in the sweep directory `dir`; the runs of `held` (their lock held by another live
// process on this host, such as a run of a sweep killed a moment ago still writing its
// checkpoint) once their lock is free. failed_before: runs found failed and not rerun. Returns
// the sweep's exit code: 0; 3 when a run failed; 4 when stopped by a signal or a run was
// interrupted.
int run_pool(const SweepSpec& spec, const std::filesystem::path& dir, int jobs, int threads,
             bool retry_failed, std::deque<PlannedRun> queue, std::vector<PlannedRun> held,
             int failed_before);

}  // namespace densa::app
