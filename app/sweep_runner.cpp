#include "app/sweep_runner.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <map>
#include <thread>

#include "app/child_process.hpp"
#include "app/slurm_script.hpp"
#include "app/sweep_dir.hpp"
#include "app/sweep_spec.hpp"
#include "app/thread_count.hpp"
#include "engine/errors.hpp"
#include "io/summary.hpp"

namespace densa::app {

namespace fs = std::filesystem;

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

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int s) { g_stop_signal = s; }

// SIGINT, SIGTERM and SIGHUP set g_stop_signal while this lives (without SA_RESTART, so that a
// sleep or wait returns at once).
class StopSignals {
 public:
  StopSignals() {
    g_stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    for (std::size_t k = 0; k < 3; ++k) sigaction(kSignals[k], &sa, &old_[k]);
  }
  ~StopSignals() {
    for (std::size_t k = 0; k < 3; ++k) sigaction(kSignals[k], &old_[k], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  static constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old_[3]{};
};

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "n/a";
  const auto t = static_cast<long>(std::llround(s));
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return fmt::format("exit {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {}", WTERMSIG(status));
  return "ended";
}

double cpu_seconds_self() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Planned {
  std::size_t run;
  RunAction action;
  RunStatus status;
};

fs::path default_out(const SweepSpec& spec) { return spec.file.parent_path() / spec.file.stem(); }

// The local pool: J children at a time, a progress line on a terminal, plain lines otherwise.
class Pool {
 public:
  Pool(const SweepSpec& spec, fs::path dir, int jobs, int threads, bool retry_failed)
      : spec_(spec),
        dir_(std::move(dir)),
        jobs_(jobs),
        threads_(threads),
        retry_failed_(retry_failed),
        tty_(::isatty(STDOUT_FILENO) != 0) {}

  // Runs `queue`; the runs of `held` (their lock held by another live process on this host, such
  // as a run of a sweep killed a moment ago still writing its checkpoint) once their lock is
  // free. Returns the sweep's exit code.
  int run(std::deque<Planned> queue, std::vector<Planned> held, int failed_before) {
    StopSignals signals;
    total_ = queue.size() + held.size();
    queued_ = queue;
    held_ = std::move(held);
    for (const auto& h : held_)
      say(fmt::format("waiting for {}: its directory is being written by {}", spec_.runs[h.run].dir,
                      h.status.detail));
    auto last_poll = Clock::now();
    const auto t0 = Clock::now();
    bool forwarded = false;
    auto last_draw = Clock::now() - std::chrono::seconds(10);
    while (!queued_.empty() || !slots_.empty() || (!held_.empty() && !g_stop_signal)) {
      if (!held_.empty() && Clock::now() - last_poll > std::chrono::seconds(1)) {
        last_poll = Clock::now();
        poll_held();
      }
      while (!g_stop_signal && static_cast<int>(slots_.size()) < jobs_ && !queued_.empty()) {
        const Planned next = queued_.front();
        queued_.pop_front();
        start(next);
      }
      if (g_stop_signal && !forwarded) {
        forwarded = true;
        say(
            fmt::format("densa sweep: signal {} received: stopping {} runs (each writes its "
                        "checkpoint); {} not started",
                        static_cast<int>(g_stop_signal), slots_.size(), queued_.size()));
        for (const auto& s : slots_) ::kill(s.pid, SIGTERM);
        left_ += queued_.size() + held_.size();
        queued_.clear();
        held_.clear();
      }
      int status = 0;
      const pid_t pid = ::waitpid(-1, &status, WNOHANG);
      if (pid > 0) {
        finish(pid, status);
        continue;
      }
      if (pid < 0 && errno == ECHILD) {
        slots_.clear();
        continue;
      }
      if (tty_ && Clock::now() - last_draw > std::chrono::seconds(1)) {
        draw();
        last_draw = Clock::now();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (tty_) std::cout << "\r\033[K";
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    std::cout << fmt::format(
        "densa sweep: {} runs in {}: {} done, {} failed, {} interrupted, {} not started; {:.1f} s "
        "wall, the sweep's own CPU time {:.3f} s\n",
        total_, dir_.string(), done_, failed_, stopped_, left_, wall, cpu_seconds_self());
    if (g_stop_signal) return 4;
    if (failed_ + failed_before > 0) return 3;
    return stopped_ > 0 ? 4 : 0;
  }

 private:
  struct Slot {
    pid_t pid;
    Planned plan;
    Clock::time_point t0;
    double strain0;
    double strain_now;
  };

  // The held runs whose lock is free go to the queue (or are counted, if they ended).
  void poll_held() {
    for (auto it = held_.begin(); it != held_.end();) {
      const RunStatus s = inspect_run(dir_ / spec_.runs[it->run].dir);
      if (s.state == RunState::running) {
        ++it;
        continue;
      }
      const RunAction act = plan_action(s, retry_failed_, false);
      if (act == RunAction::skip_done) {
        ++done_;
      } else if (act == RunAction::skip_failed) {
        ++failed_;
      } else {
        queued_.push_back({it->run, act, s});
      }
      it = held_.erase(it);
    }
  }

  void say(const std::string& line) {
    if (tty_) std::cout << "\r\033[K";
    std::cout << line << "\n";
    if (tty_) draw();
    std::cout.flush();
  }

  std::string counts() {
    return fmt::format("done {}/{}, running {}, failed {}, queued {}, ETA {}", done_, total_,
                       slots_.size(), failed_, queued_.size(), duration(eta()));
  }

  void draw() {
    for (auto& s : slots_) {
      const double x = last_thermo_strain(dir_ / spec_.runs[s.plan.run].dir);
      if (std::isfinite(x)) s.strain_now = x;
    }
    std::cout << "\r\033[K" << counts() << std::flush;
  }

  // Remaining strain of the running and queued runs over the strain rate per process measured
  // so far (finished runs and the running ones), spread over the job slots.
  double eta() const {
    double strain = finished_strain_, seconds = finished_seconds_;
    double left = 0.0;
    const auto now = Clock::now();
    for (const auto& s : slots_) {
      const double target = spec_.runs[s.plan.run].params.shear.strain;
      strain += std::max(0.0, s.strain_now - s.strain0);
      seconds += std::chrono::duration<double>(now - s.t0).count();
      left += std::max(0.0, target - s.strain_now);
    }
    for (const auto& q : queued_) {
      const double from =
          std::isfinite(q.status.strain) && q.action == RunAction::resume ? q.status.strain : 0.0;
      left += std::max(0.0, spec_.runs[q.run].params.shear.strain - from);
    }
    if (!(strain > 0.0) || !(seconds > 0.0)) return std::nan("");
    const double per_process = strain / seconds;
    const double busy = static_cast<double>(
        std::min<std::size_t>(static_cast<std::size_t>(jobs_), slots_.size() + queued_.size()));
    return busy > 0 ? left / (per_process * busy) : 0.0;
  }

  void start(const Planned& p) {
    const SweepRun& r = spec_.runs[p.run];
    const fs::path d = dir_ / r.dir;
    prepare_run_dir(r, dir_, p.action != RunAction::resume);
    clear_exit(d);
    const auto args = child_args(r.dir, r.from.string(), p.action, threads_);
    const pid_t pid = spawn_densa(args, dir_, d / "densa.log");
    const double s0 =
        p.action == RunAction::resume && std::isfinite(p.status.strain) ? p.status.strain : 0.0;
    slots_.push_back({pid, p, Clock::now(), s0, s0});
    ++started_;
    say(fmt::format("[{}/{}] {} {} ({} x{} thread{})", started_, total_,
                    p.action == RunAction::resume ? "resume" : "start", r.dir, args[0], threads_,
                    threads_ > 1 ? "s" : ""));
  }

  void finish(pid_t pid, int status) {
    auto it =
        std::find_if(slots_.begin(), slots_.end(), [&](const Slot& s) { return s.pid == pid; });
    if (it == slots_.end()) return;
    const Slot slot = *it;
    slots_.erase(it);
    const SweepRun& r = spec_.runs[slot.plan.run];
    const fs::path d = dir_ / r.dir;
    const double secs = std::chrono::duration<double>(Clock::now() - slot.t0).count();
    record_exit(d, status, slot.plan.action == RunAction::resume ? "resume" : "run", secs);
    const RunStatus s = inspect_run(d);
    const double reached = std::isfinite(s.strain) ? s.strain : slot.strain_now;
    finished_strain_ += std::max(0.0, reached - slot.strain0);
    finished_seconds_ += secs;
    std::string what;
    if (s.state == RunState::done) {
      ++done_;
      what = fmt::format("done {} in {}", r.dir, duration(secs));
    } else if (s.state == RunState::failed) {
      ++failed_;
      what = fmt::format("FAILED {}: {} ({}; see {})", r.dir, s.detail, exit_text(status),
                         (d / "densa.log").string());
    } else {
      ++stopped_;
      what = fmt::format("interrupted {} at strain {:.4g} ({}){}", r.dir, reached,
                         exit_text(status), s.checkpoint ? "; resumable" : "");
    }
    say(fmt::format("{}  [{}]", what, counts()));
  }

  const SweepSpec& spec_;
  fs::path dir_;
  int jobs_, threads_;
  bool retry_failed_;
  bool tty_;
  std::size_t total_ = 0;
  std::size_t started_ = 0;
  int done_ = 0, failed_ = 0;
  std::size_t stopped_ = 0, left_ = 0;
  std::deque<Planned> queued_;
  std::vector<Planned> held_;
  std::vector<Slot> slots_;
  double finished_strain_ = 0.0, finished_seconds_ = 0.0;
};

SlurmOptions slurm_options(const SweepSpec& spec, const SweepArgs& a) {
  SlurmOptions o = spec.slurm;
  if (!a.partition.empty()) o.partition = a.partition;
  if (!a.time.empty()) o.time = a.time;
  if (!a.account.empty()) o.account = a.account;
  for (const auto& e : a.sbatch_extra) o.extra.push_back(e);
  if (a.signal_seconds > 0) o.signal_seconds = a.signal_seconds;
  return o;
}

}  // namespace

int sweep_command(const SweepArgs& a) {
  const SweepSpec spec = load_sweep(a.file);
  const int threads = a.threads > 0 ? a.threads : kDefaultSweepThreads;
  const int jobs = a.jobs > 0 ? a.jobs : std::max(1, available_cpus() / threads);
  std::error_code ec;
  const fs::path out = fs::absolute(a.out.empty() ? default_out(spec) : fs::path(a.out), ec);
  const nlohmann::json manifest = sweep_manifest(spec);

  // A directory holding something else is refused before anything is written.
  std::optional<nlohmann::json> old;
  const bool existed = fs::exists(out);
  if (existed) {
    if (!fs::is_directory(out))
      throw InputError(fmt::format("--out '{}' exists and is not a directory", out.string()));
    old = read_manifest(out);
    if (old) {
      const std::string diff = manifest_difference(*old, manifest);
      if (!diff.empty() && !a.force)
        throw InputError(fmt::format(
            "'{}' holds a different sweep ({}); use another --out, or --force to take it over "
            "(runs whose config changed start over)",
            out.string(), diff));
    } else if (!fs::is_empty(out) && !a.force) {
      throw InputError(
          fmt::format("'{}' is not empty and holds no sweep.json; use another --out, or --force",
                      out.string()));
    }
  }
  const SlurmOptions slurm = slurm_options(spec, a);
  if (a.slurm && !a.dry_run && find_on_path("sbatch").empty())
    throw InputError(
        "--slurm: 'sbatch' is not on PATH (is this a SLURM login node?); nothing created, nothing "
        "submitted");

  // The plan.
  std::set<std::string> queued;
  if (a.slurm && existed) queued = queued_runs(out);
  std::deque<Planned> todo;
  std::vector<Planned> held;  // runs another process on this host is writing: waited for
  std::map<RunAction, int> count;
  for (std::size_t k = 0; k < spec.runs.size(); ++k) {
    const SweepRun& r = spec.runs[k];
    const fs::path d = out / r.dir;
    const RunStatus s = fs::is_directory(d) ? inspect_run(d) : RunStatus{};
    const auto h = old ? manifest_hash(*old, r.dir) : std::nullopt;
    const bool changed = fs::is_directory(d) && (!h || *h != r.config_hash);
    RunAction act = plan_action(s, a.retry_failed, changed);
    if (queued.count(r.dir) && act != RunAction::skip_done) act = RunAction::skip_running;
    ++count[act];
    if (act == RunAction::start || act == RunAction::start_over || act == RunAction::resume)
      todo.push_back({k, act, s});
    else if (act == RunAction::skip_running && !a.slurm && !s.other_host)
      held.push_back({k, act, s});
    if (a.dry_run && !a.slurm)
      std::cout << fmt::format("{:<32} {}{}\n", r.dir, action_name(act),
                               queued.count(r.dir) ? " (queued in SLURM)" : "");
  }
  const int failed_before = count[RunAction::skip_failed];
  const std::string plan_line = fmt::format(
      "densa sweep: {} runs in {}: {} done, {} to start, {} to start over, {} to resume, {} "
      "failed{}, {} running elsewhere{}",
      spec.runs.size(), out.string(), count[RunAction::skip_done], count[RunAction::start],
      count[RunAction::start_over], count[RunAction::resume], failed_before,
      failed_before > 0 && !a.retry_failed ? " (--retry-failed reruns them)" : "",
      count[RunAction::skip_running],
      a.slurm ? "" : fmt::format("; {} x {} thread{}", jobs, threads, threads > 1 ? "s" : ""));

  if (a.slurm) {
    SlurmArray arr;
    arr.densa = densa_executable();
    arr.sweep_dir = out;
    arr.threads = threads;
    arr.retry_failed = a.retry_failed;
    arr.options = slurm;
    for (const auto& t : todo) arr.runs.push_back(spec.runs[t.run].dir);
    if (a.dry_run) {
      std::cerr << plan_line << "\n";
      if (arr.runs.empty()) {
        std::cerr << "densa sweep: nothing to submit\n";
        return 0;
      }
      std::cout << slurm_array_script(arr);
      return 0;
    }
    std::cout << plan_line << "\n";
    if (arr.runs.empty()) {
      std::cout << "densa sweep: nothing to submit\n";
      return failed_before > 0 ? 3 : 0;
    }
    fs::create_directories(out / "slurm", ec);
    if (ec)
      throw InputError(
          fmt::format("cannot create '{}': {}", (out / "slurm").string(), ec.message()));
    fs::path script;
    try {
      SweepLock lock(out);
      io::write_text_file(out / "sweep.json", manifest.dump(2) + "\n");
      for (const auto& t : todo)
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

  std::cout << plan_line << "\n";
  if (a.dry_run) return 0;
  fs::create_directories(out, ec);
  if (ec)
    throw InputError(
        fmt::format("cannot create the sweep directory '{}': {}", out.string(), ec.message()));
  SweepLock lock(out);
  io::write_text_file(out / "sweep.json", manifest.dump(2) + "\n");
  for (const auto& r : spec.runs) prepare_run_dir(r, out, false);
  if (todo.empty() && held.empty()) {
    std::cout << "densa sweep: nothing to run\n";
    return failed_before > 0 ? 3 : 0;
  }
  Pool pool(spec, out, jobs, threads, a.retry_failed);
  return pool.run(std::move(todo), std::move(held), failed_before);
}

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

}  // namespace

int sweep_task_command(const SweepTaskArgs& a) {
  const fs::path dir = fs::absolute(a.dir);
  const nlohmann::json run = manifest_run(dir, a.run);
  const fs::path d = dir / a.run;
  StopSignals signals;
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
  const auto t0 = Clock::now();
  const pid_t pid = spawn_densa(child_args(a.run, from, act, a.threads), dir, d / "densa.log");
  int status = 0;
  bool forwarded = false;
  while (true) {
    if (g_stop_signal && !forwarded) {
      forwarded = true;
      std::cout << fmt::format("densa sweep-task {}: signal {}: stopping the run\n", a.run,
                               static_cast<int>(g_stop_signal));
      std::cout.flush();
      ::kill(pid, SIGTERM);
    }
    const pid_t w = ::waitpid(pid, &status, 0);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) return 2;
  }
  record_exit(d, status, act == RunAction::resume ? "resume" : "run",
              std::chrono::duration<double>(Clock::now() - t0).count());
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::cout << fmt::format("densa sweep-task {}: {} ({})\n", a.run, exit_text(status),
                           run_state_name(inspect_run(d).state));
  const bool stopped = g_stop_signal != 0 || code == 4;
  if (a.requeue && stopped && inspect_run(d).state != RunState::done) {
    const char* array = std::getenv("SLURM_ARRAY_JOB_ID");
    const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* job = std::getenv("SLURM_JOB_ID");
    const std::string id = array && task ? fmt::format("{}_{}", array, task) : job ? job : "";
    if (!id.empty()) {
      std::string text;
      const int st = run_program({"scontrol", "requeue", id}, text);
      std::cout << fmt::format("densa sweep-task {}: scontrol requeue {}: {}{}\n", a.run, id,
                               exit_text(st), text.empty() ? "" : " " + text);
      std::cout.flush();
    }
  }
  return code;
}

}  // namespace densa::app
