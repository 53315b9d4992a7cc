// Starting `densa run|resume` of one run as a child process of the sweep (fork and exec of the
// running binary itself, /proc/self/exe): in its own process group, so that a terminal's Ctrl-C
// reaches the sweep alone, which passes one SIGTERM on; with SIGTERM as its parent-death signal,
// so that a sweep killed outright stops its runs the way a scheduler would (each writes its
// checkpoint and exits 4); its output appended to the run's log.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace densa::app {

// The running densa binary, absolute (for job scripts).
std::filesystem::path densa_executable();

// Starts `densa ARGS...` with the working directory `cwd`, stdout and stderr appended to `log`
// (a header line with the command first), stdin from /dev/null. Returns the child's pid.
pid_t spawn_densa(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                  const std::filesystem::path& log);

// Runs `program ARGS...` (searched on PATH), waits, and returns its exit status as waitpid
// gives it (-1 if it could not be started) with its stdout and stderr in `output`.
int run_program(const std::vector<std::string>& argv, std::string& output);

// The executable `name` on PATH, or empty.
std::filesystem::path find_on_path(const std::string& name);

// How a child ended, from its waitpid status: "exit 3", "killed by signal 9", or "ended".
std::string exit_text(int status);

}  // namespace densa::app
