// What `densa sweep` and `densa sweep-task` do with one run of a sweep, from the run's state
// (app/run_status.hpp): skip it (done, running elsewhere, failed), start it, start it over or
// resume it; and the `densa` command line of the child process that does it.
#pragma once

#include <string>
#include <vector>

#include "app/run_status.hpp"

namespace densa::app {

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
