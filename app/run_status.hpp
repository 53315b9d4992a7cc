// What state a run directory is in, read from its files alone (so that `densa sweep`, its SLURM
// tasks and `densa collect` agree, whoever wrote the run and whether they are still alive):
//   running      DIR/densa.lock names a live process (on another host: assumed live)
//   done         summary.json says "completed"
//   failed       summary.json says "failed: ..." (exit 3), or DIR/exit.json records another
//                exit code or a crash (a signal other than TERM, INT, HUP or KILL)
//   interrupted  stopped before its end: exit 4, killed by a signal, or the process vanished;
//                resumable when a checkpoint is there, started over when none is
//   not started  none of the run's outputs
#pragma once

#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace densa::app {

enum class RunState { not_started, running, interrupted, failed, done };

// "not started", "running", "interrupted", "failed", "done"
const char* run_state_name(RunState s);

struct RunStatus {
  RunState state = RunState::not_started;
  std::optional<int> exit_code;  // failed: the exit code (3 physical, 2 input, 128 + signal)
  std::string detail;            // failed: the reason; running: the lock's holder
  bool checkpoint = false;  // DIR/checkpoint.bin (or the previous one, checkpoint.prev.bin) exists
  bool outputs = false;     // io::holds_run: densa run would need --overwrite
  bool other_host = false;  // running: the lock's holder is on another host
  double strain = std::numeric_limits<double>::quiet_NaN();  // last strain in thermo.csv
};

RunStatus inspect_run(const std::filesystem::path& dir);

// The last strain written to DIR/thermo.csv (its last complete row; NaN without one).
double last_thermo_strain(const std::filesystem::path& dir);

// DIR/exit.json, written by whoever started the run once it ended: how the process ended
// (`wait_status` as waitpid gives it), with which command ("run", "resume") and after how many
// seconds (wall clock, from fork to exit).
void record_exit(const std::filesystem::path& dir, int wait_status, const std::string& command,
                 double seconds);
void clear_exit(const std::filesystem::path& dir);

// A JSON file's contents; nullopt when it is missing or not JSON (a run may be writing it).
std::optional<nlohmann::json> read_json(const std::filesystem::path& f);

// A process id lives on this host (kill(pid, 0) succeeds or is refused for permission).
bool process_alive(long pid);
std::string this_host();

}  // namespace densa::app
