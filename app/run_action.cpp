#include "app/run_action.hpp"

namespace densa::app {

RunAction plan_action(const RunStatus& s, bool retry_failed, bool config_changed) {
  if (s.state == RunState::running) return RunAction::skip_running;
  if (config_changed && s.outputs) return RunAction::start_over;
  switch (s.state) {
    case RunState::done:
      return RunAction::skip_done;
    case RunState::failed:
      return retry_failed ? RunAction::start_over : RunAction::skip_failed;
    case RunState::interrupted:
      return s.checkpoint ? RunAction::resume : RunAction::start_over;
    default:
      return s.outputs ? RunAction::start_over : RunAction::start;
  }
}

const char* action_name(RunAction a) {
  switch (a) {
    case RunAction::skip_done:
      return "done";
    case RunAction::skip_running:
      return "running elsewhere";
    case RunAction::skip_failed:
      return "failed (not rerun without --retry-failed)";
    case RunAction::start:
      return "start";
    case RunAction::start_over:
      return "start over";
    case RunAction::resume:
      return "resume";
  }
  return "?";
}

std::vector<std::string> child_args(const std::string& dir, const std::string& from, RunAction a,
                                    int threads) {
  const std::string t = std::to_string(threads);
  if (a == RunAction::resume) return {"resume", dir, "--threads", t};
  std::vector<std::string> args = {"run", dir + "/config.toml", "--out", dir, "--threads", t};
  // The run directory's old outputs go first (the run-directory contract of `densa run`).
  if (a == RunAction::start_over) args.push_back("--overwrite");
  if (!from.empty()) {
    args.push_back("--from");
    args.push_back(from);
  }
  return args;
}

}  // namespace densa::app
