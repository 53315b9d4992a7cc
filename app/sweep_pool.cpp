#include "app/sweep_pool.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <thread>

#include "app/child_process.hpp"
#include "app/sweep_dir.hpp"
#include "app/sweep_stop_signals.hpp"

namespace densa::app {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// A duration as the progress line gives it: "42s", "3m05s", "2h10m" (n/a: not known).
std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "n/a";
  const auto t = static_cast<long>(std::llround(s));
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

// The CPU time of this process (user and system), in seconds.
double cpu_seconds_self() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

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

  // run_pool (app/sweep_pool.hpp).
  int run(std::deque<PlannedRun> queue, std::vector<PlannedRun> held, int failed_before) {
    SweepStopSignals signals;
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
    while (!queued_.empty() || !slots_.empty() || (!held_.empty() && !sweep_stop_signal())) {
      if (!held_.empty() && Clock::now() - last_poll > std::chrono::seconds(1)) {
        last_poll = Clock::now();
        poll_held();
      }
      while (!sweep_stop_signal() && static_cast<int>(slots_.size()) < jobs_ && !queued_.empty()) {
        const PlannedRun next = queued_.front();
        queued_.pop_front();
        start(next);
      }
      if (sweep_stop_signal() && !forwarded) {
        forwarded = true;
        say(
            fmt::format("densa sweep: signal {} received: stopping {} runs (each writes its "
                        "checkpoint); {} not started",
                        sweep_stop_signal(), slots_.size(), queued_.size()));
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
    if (sweep_stop_signal()) return 4;
    if (failed_ + failed_before > 0) return 3;
    return stopped_ > 0 ? 4 : 0;
  }

 private:
  struct Slot {
    pid_t pid;
    PlannedRun plan;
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

  void start(const PlannedRun& p) {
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
  std::deque<PlannedRun> queued_;
  std::vector<PlannedRun> held_;
  std::vector<Slot> slots_;
  double finished_strain_ = 0.0, finished_seconds_ = 0.0;
};

}  // namespace

int run_pool(const SweepSpec& spec, const fs::path& dir, int jobs, int threads, bool retry_failed,
             std::deque<PlannedRun> queue, std::vector<PlannedRun> held, int failed_before) {
  Pool pool(spec, dir, jobs, threads, retry_failed);
  return pool.run(std::move(queue), std::move(held), failed_before);
}

}  // namespace densa::app
