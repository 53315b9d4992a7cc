#include "app/slurm_script.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/child_process.hpp"
#include "engine/errors.hpp"
#include "io/summary.hpp"

namespace densa::app {

namespace fs = std::filesystem;

namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

fs::path submissions_file(const fs::path& dir) { return dir / "slurm" / "submissions.json"; }

nlohmann::json read_submissions(const fs::path& dir) {
  std::ifstream in(submissions_file(dir));
  if (!in) return nlohmann::json::array();
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.is_array()) return j;
  } catch (const nlohmann::json::exception&) {
  }
  throw InputError(
      fmt::format("'{}' is not a list of submissions", submissions_file(dir).string()));
}

}  // namespace

std::string slurm_array_script(const SlurmArray& a) {
  const SlurmOptions& o = a.options;
  const std::string name =
      o.job_name.empty() ? "densa-" + a.sweep_dir.filename().string() : o.job_name;
  std::string s = "#!/bin/bash\n";
  s += fmt::format("#SBATCH --job-name={}\n", name);
  s += fmt::format("#SBATCH --array=0-{}{}\n", a.runs.size() - 1,
                   o.max_parallel > 0 ? fmt::format("%{}", o.max_parallel) : "");
  s += "#SBATCH --ntasks=1\n";
  s += fmt::format("#SBATCH --cpus-per-task={}\n", a.threads);
  s += fmt::format("#SBATCH --signal=B:TERM@{}\n", o.signal_seconds);
  s += "#SBATCH --requeue\n";
  s += "#SBATCH --open-mode=append\n";
  s += fmt::format("#SBATCH --output={}\n", (a.sweep_dir / "slurm" / "%A_%a.out").string());
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.time.empty()) s += fmt::format("#SBATCH --time={}\n", o.time);
  if (!o.account.empty()) s += fmt::format("#SBATCH --account={}\n", o.account);
  for (const auto& e : o.extra) s += fmt::format("#SBATCH {}\n", e);
  s += "#\n";
  s +=
      "# Written by densa sweep --slurm: one task per run still to do. Each task runs or resumes\n";
  s += "# its run; stopped by SLURM (SIGTERM), the run writes its checkpoint and the task is\n";
  s += "# requeued to resume from it. Rerunning `densa sweep --slurm` submits what is left.\n";
  s += "runs=(\n";
  for (const auto& r : a.runs) s += "  " + shell_quote(r) + "\n";
  s += ")\n";
  s += fmt::format("export OMP_NUM_THREADS={}\n", a.threads);
  s += fmt::format(
      "exec {} sweep-task {} \"${{runs[$SLURM_ARRAY_TASK_ID]}}\" --threads {} --requeue{}\n",
      shell_quote(a.densa.string()), shell_quote(a.sweep_dir.string()), a.threads,
      a.retry_failed ? " --retry-failed" : "");
  return s;
}

std::set<std::string> queued_runs(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& sub : read_submissions(dir)) {
    const std::string job = sub.value("job_id", "");
    const auto runs = sub.value("runs", std::vector<std::string>{});
    if (job.empty()) continue;
    std::string text;
    const int st = run_program({"squeue", "-h", "-r", "-j", job, "-o", "%i %T"}, text);
    if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) continue;  // a job squeue forgot
    std::istringstream lines(text);
    std::string id, state;
    while (lines >> id >> state) {
      const auto us = id.find('_');
      if (us == std::string::npos) continue;
      const std::string task = id.substr(us + 1);
      if (task.find_first_not_of("0123456789") != std::string::npos) continue;
      const std::size_t k = std::stoul(task);
      if (k < runs.size()) out.insert(runs[k]);
    }
  }
  return out;
}

std::string submit_script(const fs::path& script) {
  if (find_on_path("sbatch").empty())
    throw InputError(
        "--slurm: 'sbatch' is not on PATH (is this a SLURM login node?); nothing submitted");
  std::string text;
  const int st = run_program({"sbatch", "--parsable", script.string()}, text);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    const std::string how = st == -1        ? "could not be started"
                            : WIFEXITED(st) ? fmt::format("exited with {}", WEXITSTATUS(st))
                                            : fmt::format("was killed by signal {}", WTERMSIG(st));
    throw InputError(
        fmt::format("sbatch {}: {}; nothing submitted", how, text.empty() ? "(no message)" : text));
  }
  // --parsable prints "jobid" or "jobid;cluster".
  const std::string id = text.substr(0, text.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(
        fmt::format("sbatch printed '{}', not a job id; check the queue (squeue)", text));
  return id;
}

void record_submission(const fs::path& dir, const std::string& job_id, const fs::path& script,
                       const std::vector<std::string>& runs) {
  nlohmann::json subs = read_submissions(dir);
  subs.push_back({{"job_id", job_id},
                  {"script", fs::relative(script, dir).string()},
                  {"time", static_cast<long>(std::time(nullptr))},
                  {"runs", runs}});
  io::write_text_file(submissions_file(dir), subs.dump(2) + "\n");
}

fs::path next_script_path(const fs::path& dir) {
  for (int k = 1;; ++k) {
    const fs::path p = dir / "slurm" / fmt::format("array_{}.sh", k);
    if (!fs::exists(p)) return p;
  }
}

}  // namespace densa::app
