#include "app/sweep_task.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/child_process.hpp"
#include "app/run_action.hpp"
#include "app/run_status.hpp"
#include "app/sweep_dir.hpp"
#include "app/sweep_stop_signals.hpp"
#include "engine/errors.hpp"

namespace densa::app {

namespace fs = std::filesystem;

namespace {

// The run `name` of the manifest in `dir`.
nlohmann::json manifest_run(const fs::path& dir, const std::string& name) {
  const auto m = read_manifest(dir);
  if (!m)
    throw InputError(fmt::format("'{}' is not a sweep directory (no sweep.json)", dir.string()));
  for (const auto& r : (*m)["runs"])
    if (r.value("dir", "") == name) return r;
  throw InputError(fmt::format("'{}' has no run '{}' (sweep.json)", dir.string(), name));
}

// Waits for the run's child `pid` (its waitpid status into `status`), passing a stop signal on to
// it once. False when waiting failed.
bool wait_for_run(pid_t pid, const std::string& run, int& status) {
  bool forwarded = false;
  while (true) {
    if (sweep_stop_signal() && !forwarded) {
      forwarded = true;
      std::cout << fmt::format("densa sweep-task {}: signal {}: stopping the run\n", run,
                               sweep_stop_signal());
      std::cout.flush();
      ::kill(pid, SIGTERM);
    }
    const pid_t w = ::waitpid(pid, &status, 0);
    if (w == pid) return true;
    if (w < 0 && errno != EINTR) return false;
  }
}

// Asks SLURM to requeue this task (scontrol requeue), when it runs inside SLURM.
void requeue_task(const std::string& run) {
  const char* array = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* job = std::getenv("SLURM_JOB_ID");
  const std::string id = array && task ? fmt::format("{}_{}", array, task) : job ? job : "";
  if (id.empty()) return;
  std::string text;
  const int st = run_program({"scontrol", "requeue", id}, text);
  std::cout << fmt::format("densa sweep-task {}: scontrol requeue {}: {}{}\n", run, id,
                           exit_text(st), text.empty() ? "" : " " + text);
  std::cout.flush();
}

}  // namespace

int sweep_task_command(const SweepTaskArgs& a) {
  const fs::path dir = fs::absolute(a.dir);
  const nlohmann::json run = manifest_run(dir, a.run);
  const fs::path d = dir / a.run;
  SweepStopSignals signals;
  const RunStatus s = inspect_run(d);
  const RunAction act = plan_action(s, a.retry_failed, false);
  const std::string from = run["from"].is_string() ? run["from"].get<std::string>() : "";
  std::cout << fmt::format("densa sweep-task {}: {} ({})\n", a.run, action_name(act),
                           run_state_name(s.state));
  std::cout.flush();
  if (act == RunAction::skip_done) return 0;
  if (act == RunAction::skip_running) {
    std::cerr << fmt::format("densa sweep-task: '{}' is being run by {}\n", d.string(), s.detail);
    return 2;
  }
  if (act == RunAction::skip_failed) {
    std::cerr << fmt::format("densa sweep-task: '{}' failed ({}); --retry-failed reruns it\n",
                             d.string(), s.detail);
    return s.exit_code.value_or(3);
  }
  if (!fs::exists(d / "config.toml"))
    throw InputError(fmt::format("'{}' has no config.toml", d.string()));
  clear_exit(d);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = spawn_densa(child_args(a.run, from, act, a.threads), dir, d / "densa.log");
  int status = 0;
  if (!wait_for_run(pid, a.run, status)) return 2;
  record_exit(d, status, act == RunAction::resume ? "resume" : "run",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::cout << fmt::format("densa sweep-task {}: {} ({})\n", a.run, exit_text(status),
                           run_state_name(inspect_run(d).state));
  const bool stopped = sweep_stop_signal() != 0 || code == 4;
  if (a.requeue && stopped && inspect_run(d).state != RunState::done) requeue_task(a.run);
  return code;
}

}  // namespace densa::app
