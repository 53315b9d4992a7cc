#include "app/sweep_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "app/child_process.hpp"
#include "app/run_action.hpp"
#include "app/slurm_script.hpp"
#include "app/sweep_dir.hpp"
#include "app/sweep_pool.hpp"
#include "app/sweep_spec.hpp"
#include "app/thread_count.hpp"
#include "engine/errors.hpp"
#include "io/summary.hpp"

namespace densa::app {

namespace fs = std::filesystem;

namespace {

fs::path default_out(const SweepSpec& spec) { return spec.file.parent_path() / spec.file.stem(); }

SlurmOptions slurm_options(const SweepSpec& spec, const SweepArgs& a) {
  SlurmOptions o = spec.slurm;
  if (!a.partition.empty()) o.partition = a.partition;
  if (!a.time.empty()) o.time = a.time;
  if (!a.account.empty()) o.account = a.account;
  for (const auto& e : a.sbatch_extra) o.extra.push_back(e);
  if (a.signal_seconds > 0) o.signal_seconds = a.signal_seconds;
  return o;
}

// The sweep directory as found: whether it exists, and the manifest it holds.
struct FoundDir {
  bool existed = false;
  std::optional<nlohmann::json> manifest;
};

// A directory holding something else than this sweep is refused (without --force) before
// anything is written.
FoundDir check_sweep_dir(const fs::path& out, const SweepSpec& spec, const nlohmann::json& manifest,
                         bool force) {
  FoundDir found;
  found.existed = fs::exists(out);
  if (!found.existed) return found;
  if (!fs::is_directory(out))
    throw InputError(fmt::format("--out '{}' exists and is not a directory", out.string()));
  found.manifest = read_manifest(out);
  if (found.manifest) {
    found.manifest = with_recognised_configs(std::move(*found.manifest), spec, out);
    const std::string diff = manifest_difference(*found.manifest, manifest);
    if (!diff.empty() && !force)
      throw InputError(fmt::format(
          "'{}' holds a different sweep ({}); use another --out, or --force to take it over "
          "(runs whose config changed start over)",
          out.string(), diff));
  } else if (!fs::is_empty(out) && !force) {
    throw InputError(fmt::format(
        "'{}' is not empty and holds no sweep.json; use another --out, or --force", out.string()));
  }
  return found;
}

// What the sweep does with each run.
struct SweepPlan {
  std::deque<PlannedRun> todo;
  std::vector<PlannedRun> held;  // runs another process on this host is writing: waited for
  std::map<RunAction, int> count;
};

// The plan of every run from its directory in `out`; `queued`: the runs SLURM has queued. A
// local dry run lists each run's action.
SweepPlan plan_runs(const SweepSpec& spec, const fs::path& out, const FoundDir& found,
                    const std::set<std::string>& queued, const SweepArgs& a) {
  SweepPlan plan;
  for (std::size_t k = 0; k < spec.runs.size(); ++k) {
    const SweepRun& r = spec.runs[k];
    const fs::path d = out / r.dir;
    const RunStatus s = fs::is_directory(d) ? inspect_run(d) : RunStatus{};
    const auto h = found.manifest ? manifest_hash(*found.manifest, r.dir) : std::nullopt;
    const bool changed = fs::is_directory(d) && (!h || *h != r.config_hash);
    RunAction act = plan_action(s, a.retry_failed, changed);
    if (queued.count(r.dir) && act != RunAction::skip_done) act = RunAction::skip_running;
    ++plan.count[act];
    if (act == RunAction::start || act == RunAction::start_over || act == RunAction::resume)
      plan.todo.push_back({k, act, s});
    else if (act == RunAction::skip_running && !a.slurm && !s.other_host)
      plan.held.push_back({k, act, s});
    if (a.dry_run && !a.slurm)
      std::cout << fmt::format("{:<32} {}{}\n", r.dir, action_name(act),
                               queued.count(r.dir) ? " (queued in SLURM)" : "");
  }
  return plan;
}

// "densa sweep: N runs in DIR: ... done, ... to start, ..."
std::string plan_line(const SweepSpec& spec, const fs::path& out, SweepPlan& plan,
                      const SweepArgs& a, int jobs, int threads) {
  const int failed_before = plan.count[RunAction::skip_failed];
  return fmt::format(
      "densa sweep: {} runs in {}: {} done, {} to start, {} to start over, {} to resume, {} "
      "failed{}, {} running elsewhere{}",
      spec.runs.size(), out.string(), plan.count[RunAction::skip_done],
      plan.count[RunAction::start], plan.count[RunAction::start_over],
      plan.count[RunAction::resume], failed_before,
      failed_before > 0 && !a.retry_failed ? " (--retry-failed reruns them)" : "",
      plan.count[RunAction::skip_running],
      a.slurm ? "" : fmt::format("; {} x {} thread{}", jobs, threads, threads > 1 ? "s" : ""));
}

// Writes the manifest, the run directories of the runs to do and the job script, and submits it
// (with --dry-run: prints the script); nothing submitted leaves nothing behind.
int submit_array(const SweepSpec& spec, const SweepArgs& a, const fs::path& out, bool existed,
                 const nlohmann::json& manifest, const SweepPlan& plan, const std::string& line,
                 int failed_before, int threads) {
  SlurmArray arr;
  arr.densa = densa_executable();
  arr.sweep_dir = out;
  arr.threads = threads;
  arr.retry_failed = a.retry_failed;
  arr.options = slurm_options(spec, a);
  for (const auto& t : plan.todo) arr.runs.push_back(spec.runs[t.run].dir);
  if (a.dry_run) {
    std::cerr << line << "\n";
    if (arr.runs.empty()) {
      std::cerr << "densa sweep: nothing to submit\n";
      return 0;
    }
    std::cout << slurm_array_script(arr);
    return 0;
  }
  std::cout << line << "\n";
  if (arr.runs.empty()) {
    std::cout << "densa sweep: nothing to submit\n";
    return failed_before > 0 ? 3 : 0;
  }
  std::error_code ec;
  fs::create_directories(out / "slurm", ec);
  if (ec)
    throw InputError(fmt::format("cannot create '{}': {}", (out / "slurm").string(), ec.message()));
  fs::path script;
  try {
    SweepLock lock(out);
    io::write_text_file(out / "sweep.json", manifest.dump(2) + "\n");
    for (const auto& t : plan.todo)
      prepare_run_dir(spec.runs[t.run], out, t.action != RunAction::resume);
    script = next_script_path(out);
    io::write_text_file(script, slurm_array_script(arr));
    const std::string job = submit_script(script);
    record_submission(out, job, script, arr.runs);
    std::cout << fmt::format(
        "Submitted job array {} ({} tasks, {}); script {}\n", job, arr.runs.size(),
        fmt::format("{} thread{} each", threads, threads > 1 ? "s" : ""), script.string());
    std::cout << job << "\n";
  } catch (const InputError&) {
    // Nothing submitted: a directory this call created goes again; otherwise the script.
    if (!existed) {
      fs::remove_all(out, ec);
    } else if (!script.empty()) {
      fs::remove(script, ec);
    }
    throw;
  }
  return 0;
}

// Writes the manifest and every run's directory, and runs the plan in the local pool.
int run_here(const SweepSpec& spec, const SweepArgs& a, const fs::path& out,
             const nlohmann::json& manifest, SweepPlan plan, const std::string& line,
             int failed_before, int jobs, int threads) {
  std::cout << line << "\n";
  if (a.dry_run) return 0;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
    throw InputError(
        fmt::format("cannot create the sweep directory '{}': {}", out.string(), ec.message()));
  SweepLock lock(out);
  io::write_text_file(out / "sweep.json", manifest.dump(2) + "\n");
  for (const auto& r : spec.runs) prepare_run_dir(r, out, false);
  if (plan.todo.empty() && plan.held.empty()) {
    std::cout << "densa sweep: nothing to run\n";
    return failed_before > 0 ? 3 : 0;
  }
  return run_pool(spec, out, jobs, threads, a.retry_failed, std::move(plan.todo),
                  std::move(plan.held), failed_before);
}

}  // namespace

int sweep_command(const SweepArgs& a) {
  const SweepSpec spec = load_sweep(a.file);
  const int threads = a.threads > 0 ? a.threads : kDefaultSweepThreads;
  const int jobs = a.jobs > 0 ? a.jobs : std::max(1, available_cpus() / threads);
  std::error_code ec;
  const fs::path out = fs::absolute(a.out.empty() ? default_out(spec) : fs::path(a.out), ec);
  const nlohmann::json manifest = sweep_manifest(spec);
  const FoundDir found = check_sweep_dir(out, spec, manifest, a.force);
  if (a.slurm && !a.dry_run && find_on_path("sbatch").empty())
    throw InputError(
        "--slurm: 'sbatch' is not on PATH (is this a SLURM login node?); nothing created, nothing "
        "submitted");
  const std::set<std::string> queued =
      a.slurm && found.existed ? queued_runs(out) : std::set<std::string>{};
  SweepPlan plan = plan_runs(spec, out, found, queued, a);
  const int failed_before = plan.count[RunAction::skip_failed];
  const std::string line = plan_line(spec, out, plan, a, jobs, threads);
  if (a.slurm)
    return submit_array(spec, a, out, found.existed, manifest, plan, line, failed_before, threads);
  return run_here(spec, a, out, manifest, std::move(plan), line, failed_before, jobs, threads);
}

}  // namespace densa::app
