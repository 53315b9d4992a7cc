#include "app/bench_command.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "app/thread_count.hpp"
#include "engine/errors.hpp"
#include "engine/force_pass/pair_forces.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "io/summary.hpp"

namespace densa::app {

// The reference cases (docs/performance.md): the paper's system (N = 1000, phi = 0.56,
// dt = 2e-3) with contact + drag only, and with the full model (friction, lubrication, drag,
// 30 % active; bench/full_model.toml is the same physics as a config file).
engine::Parameters bench_case_params(const std::string& name,
                                     const std::vector<std::string>& overrides) {
  engine::Parameters p;
  p.system.n = 1000;
  p.system.phi = 0.56;
  p.contact.friction = 1.0;
  p.run.dt = 2e-3;
  if (name == "contact") {
    p.lubrication.enabled = false;
  } else if (name == "full") {
    p.active.fraction = 0.3;
    p.active.force = 0.75;
    p.active.persistence = 1.0;
  } else {
    p = io::load_config(name, {});
  }
  for (const auto& o : overrides) io::apply_override(p, o);
  return p;
}

namespace {

struct BenchArgs {
  std::vector<std::string> cases{"contact", "full"};
  std::vector<std::string> overrides;
  std::vector<int> threads{1, 2};
  std::vector<std::string> prefetch;  // empty: as the case says (run.prefetch)
  std::int64_t steps = 2000;
  std::int64_t warmup = 200;
  double particle_steps = 0.0;  // > 0: the timed steps of each case are this over its N
  int rounds = 1;           // the whole list of cases and thread counts, this many times in turn
  bool per_cpu = false;     // each 1-thread entry once on every CPU of the process, pinned there
  bool per_thread = false;  // a line per thread of a team under its entry: its parts' times
  std::string json;
};

// A case ending in .bin is a checkpoint (densa run writes one): its state, without packing.
bool is_checkpoint_case(const std::string& name) {
  return name.size() > 4 && name.compare(name.size() - 4, 4, ".bin") == 0;
}

// The case's name in the tables: a checkpoint by its run's directory (DIR/checkpoint.bin ->
// DIR's last name), anything else as given; the last 14 characters.
std::string case_label(const std::string& name) {
  std::string label = name;
  if (is_checkpoint_case(name)) {
    const std::filesystem::path dir = std::filesystem::path(name).parent_path();
    if (!dir.filename().empty()) label = dir.filename().string();
  }
  return label.size() > 14 ? label.substr(label.size() - 14) : label;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// Times `args.steps` steps of `sim` (continuing its run) with `threads` threads, after
// `args.warmup` untimed ones; with --particle-steps P, P / N steps (at least 1) after a tenth as
// many (at least 2), so that one command times every size for about as long.
nlohmann::json bench_one(const std::string& name, engine::Simulation& sim, int threads,
                         const BenchArgs& args) {
  const engine::Parameters& p = sim.params();
  std::int64_t timed = args.steps, warmup = args.warmup;
  if (args.particle_steps > 0.0) {
    timed = std::max<std::int64_t>(
        1, std::llround(args.particle_steps / static_cast<double>(p.system.n)));
    warmup = std::max<std::int64_t>(2, timed / 10);
  }
  omp_set_num_threads(threads);
  // As in a run between outputs: no pair detail (docs/performance.md).
  sim.set_pair_detail(false);
  sim.run_steps(warmup);
  sim.reset_load_balance();
  const engine::KernelTimers before = sim.timers();
  const engine::TeamWaits waits_before = sim.forces().timing().team_waits();
  const std::vector<engine::ThreadPhases> phases_before = sim.forces().timing().thread_phases();
  const auto builds_before = sim.neighbor_builds();
  const double strain0 = sim.strain();
  const double t0 = omp_get_wtime();
  sim.run_steps(timed);
  const double seconds = omp_get_wtime() - t0;
  const auto& now = sim.timers();
  const double n = static_cast<double>(p.system.n);
  const double steps = static_cast<double>(timed);
  std::size_t interacting = 0;
  for (auto s : sim.forces().pair_forces().state) interacting += s != engine::kPairApart;
  const double pair_s = now.pair - before.pair;
  const engine::TeamWaits waits = sim.forces().timing().team_waits().since(waits_before);
  nlohmann::json j = {
      {"case", name},
      {"n", p.system.n},
      {"phi", p.system.phi},
      {"threads", threads},
      {"prefetch", p.run.prefetch},
      {"steps", timed},
      {"seconds", seconds},
      {"steps_per_second", steps / seconds},
      {"particle_steps_per_second", steps * n / seconds},
      {"cpu_seconds_per_strain",
       sim.strain() > strain0 ? seconds * threads / (sim.strain() - strain0) : 0.0},
      {"pairs_in_list", sim.pairs().size()},
      {"pairs_interacting", interacting},
      {"pair_evaluations_per_second",
       pair_s > 0 ? static_cast<double>(sim.pairs().size()) * steps / pair_s : 0.0},
      {"neighbor_builds", sim.neighbor_builds() - builds_before},
      {"load_imbalance", sim.forces().timing().pair_load_imbalance()},
      {"pair_shares", sim.forces().pair_ranges().shares()},
      {"team_wait_share", waits.share()},
      {"team_waits", io::team_waits_json(waits)},
      {"thread_phases",
       io::thread_phases_json(sim.forces().timing().thread_phases(), phases_before, threads)},
      {"peak_rss_mib", peak_rss_mib()},
      {"kernels",
       {{"neighbor", now.neighbor - before.neighbor},
        {"pair", pair_s},
        {"reduce", now.reduce - before.reduce},
        {"integrate", now.integrate - before.integrate}}}};
  return j;
}

std::unique_ptr<engine::Simulation> load_case(const std::string& c, const BenchArgs& args) {
  if (is_checkpoint_case(c)) {
    if (!args.overrides.empty())
      throw InputError(fmt::format("--set cannot change the physics of checkpoint case {}", c));
    // A checkpoint keeps its pair list's order, not its near and far segments
    // (engine/neighbors/pair_list.hpp): the list is rebuilt, so that the timed steps take it as a
    // run does.
    auto sim = io::read_checkpoint(c).sim;
    sim->refresh();
    return sim;
  }
  const engine::Parameters p = bench_case_params(c, args.overrides);
  engine::Simulation::validate(p);
  return std::make_unique<engine::Simulation>(p);
}

// The CPUs this process may run on (taskset), in increasing order.
std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

// Runs the calling thread (the OpenMP team's master) on `cpu`, or on all of `cpus` for -1.
void pin_master(int cpu, const std::vector<int>& cpus) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (cpu >= 0) {
    CPU_SET(cpu, &set);
  } else {
    for (int c : cpus) CPU_SET(c, &set);
  }
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

// Under an entry of a team (--per-thread): each thread's microseconds per step in the drift, the
// pair pass and the particle pass, and its waits after each (engine::ThreadPhases).
void print_thread_phases(const nlohmann::json& entry, double steps) {
  const auto& threads = entry["thread_phases"];
  for (std::size_t t = 0; t < threads.size(); ++t) {
    auto us = [&](const char* key) { return 1e6 * threads[t][key].get<double>() / steps; };
    std::cout << fmt::format(
        "  thread {}, us per step: drift {:.1f}, pairs {:.1f}, particles {:.1f}; waits after the "
        "drift {:.1f}, after the pairs {:.1f}, at the end {:.1f}\n",
        t, us("opening"), us("pairs"), us("particles"), us("wait_after_opening"),
        us("wait_after_pairs"), us("wait_at_end"));
  }
}

// `densa bench`'s run: the list of entries of every case, gone through --rounds times; a
// table line per entry, then (several rounds or --per-cpu) the summary of the rounds.
class BenchRun {
 public:
  explicit BenchRun(const BenchArgs& args);
  int run();

 private:
  void print_header() const;
  void add_entries(std::size_t ci);
  void load_every_case();
  void run_round(int round);
  void run_entry(int round, std::size_t ci, const BenchEntry& e);
  void print_line(int round, std::size_t ci, const BenchEntry& e, const nlohmann::json& j) const;
  void print_summary() const;

  const BenchArgs& args_;
  std::vector<engine::PrefetchMode> prefetch_modes_;  // empty: the case's own
  std::vector<int> cpus_;                             // --per-cpu: the CPUs to pin to
  // Several rounds, or pinned entries, compare entries in one summary: all cases stay loaded.
  // Otherwise one case at a time (its peak RSS is then its own, plus the earlier ones').
  bool summary_;
  nlohmann::json all_ = nlohmann::json::array();
  std::vector<std::unique_ptr<engine::Simulation>> sims_;
  std::vector<BenchEntry> entries_;
  std::vector<std::vector<double>> speed_;  // [round][entry]: particle-steps per second
};

// The thread counts and prefetch modes are checked before any packing.
BenchRun::BenchRun(const BenchArgs& args)
    : args_(args), summary_(args.rounds > 1 || args.per_cpu), sims_(args.cases.size()) {
  for (int t : args.threads) check_thread_count(t, 1, "--threads");
  if (!args.threads.empty()) {
    const std::string w = oversubscription_warning(
        *std::max_element(args.threads.begin(), args.threads.end()), available_cpus());
    if (!w.empty()) std::cerr << "densa bench: " << w << "\n";
  }
  for (const auto& m : args.prefetch) prefetch_modes_.push_back(engine::prefetch_mode_from(m));
  if (args.per_cpu) cpus_ = allowed_cpus();
  if (args.per_cpu && cpus_.empty()) throw InputError("--per-cpu: this process may run on no CPU");
}

void BenchRun::print_header() const {
  std::cout << fmt::format(
      "{:<14} {:>7} {:>5} {:>3} {:>4} {:>11} {:>13} {:>11} {:>12} {:>9} | {:>6} {:>6} {:>6} "
      "{:>6} {:>6}{}\n",
      "case", "N", "phi", "thr", "pf", "steps/s", "part-steps/s", "cpu-s/strain", "pair-eval/s",
      "RSS MiB", "neigh%", "pair%", "reduce%", "integ%", "wait%", summary_ ? " | round cpu" : "");
}

// The entries of case `ci`: each thread count with each prefetch mode; with --per-cpu, a
// 1-thread entry on each CPU.
void BenchRun::add_entries(std::size_t ci) {
  std::vector<engine::PrefetchMode> modes = prefetch_modes_;
  if (modes.empty()) modes.push_back(sims_[ci]->forces().prefetch().mode());
  for (int t : args_.threads)
    for (engine::PrefetchMode mode : modes) {
      if (t == 1 && args_.per_cpu) {
        for (int cpu : cpus_) entries_.push_back({ci, t, mode, cpu});
      } else {
        entries_.push_back({ci, t, mode, -1});
      }
    }
}

void BenchRun::load_every_case() {
  for (std::size_t ci = 0; ci < args_.cases.size(); ++ci) {
    sims_[ci] = load_case(args_.cases[ci], args_);
    add_entries(ci);
  }
  // The OpenMP team is made now, on every CPU, so that pinning the master for a 1-thread
  // entry later does not pin the other threads with it.
  if (args_.per_cpu) {
    omp_set_num_threads(*std::max_element(args_.threads.begin(), args_.threads.end()));
#pragma omp parallel
    {}
  }
}

void BenchRun::run_round(int round) {
  std::size_t next = 0;  // the entry this round runs next
  for (std::size_t ci = 0; ci < args_.cases.size(); ++ci) {
    // One packing per case (or a checkpoint's state); each entry continues the same run.
    if (!summary_) {
      sims_[ci] = load_case(args_.cases[ci], args_);
      add_entries(ci);
    }
    for (; next < entries_.size() && entries_[next].case_index == ci; ++next)
      run_entry(round, ci, entries_[next]);
    if (!summary_) sims_[ci].reset();
  }
}

void BenchRun::run_entry(int round, std::size_t ci, const BenchEntry& e) {
  engine::Simulation& sim = *sims_[ci];
  if (args_.per_cpu) pin_master(e.cpu, cpus_);
  sim.set_prefetch(e.mode);
  auto j = bench_one(args_.cases[ci], sim, e.threads, args_);
  print_line(round, ci, e, j);
  if (args_.per_thread) print_thread_phases(j, j["steps"].get<double>());
  std::cout.flush();
  speed_[static_cast<std::size_t>(round)].push_back(j["particle_steps_per_second"].get<double>());
  if (summary_) {
    j["round"] = round + 1;
    j["cpu"] = e.cpu;                  // where it was pinned (-1: not pinned)
    j["ran_on_cpu"] = sched_getcpu();  // where the master thread ended
  }
  all_.push_back(j);
}

void BenchRun::print_line(int round, std::size_t ci, const BenchEntry& e,
                          const nlohmann::json& j) const {
  const engine::Parameters& p = sims_[ci]->params();
  const double s = j["seconds"].get<double>();
  const auto& k = j["kernels"];
  std::cout << fmt::format(
      "{:<14} {:>7} {:>5.3f} {:>3} {:>4} {:>11.4g} {:>13.4g} {:>11.4g} {:>12.4g} {:>9.1f} | "
      "{:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f}{}\n",
      case_label(args_.cases[ci]), p.system.n, p.system.phi, e.threads, p.run.prefetch,
      j["steps_per_second"].get<double>(), j["particle_steps_per_second"].get<double>(),
      j["cpu_seconds_per_strain"].get<double>(), j["pair_evaluations_per_second"].get<double>(),
      j["peak_rss_mib"].get<double>(), 100 * k["neighbor"].get<double>() / s,
      100 * k["pair"].get<double>() / s, 100 * k["reduce"].get<double>() / s,
      100 * k["integrate"].get<double>() / s, 100 * j["team_wait_share"].get<double>(),
      summary_
          ? fmt::format(" | {:>5} {:>3}", round + 1, e.cpu >= 0 ? std::to_string(e.cpu) : "all")
          : "");
}

void BenchRun::print_summary() const {
  std::vector<std::string> labels;
  std::vector<std::int64_t> sizes;
  for (std::size_t ci = 0; ci < args_.cases.size(); ++ci) {
    labels.push_back(case_label(args_.cases[ci]));
    sizes.push_back(sims_[ci]->params().system.n);
  }
  print_round_summary(labels, sizes, entries_, speed_);
}

int BenchRun::run() {
  print_header();
  if (summary_) load_every_case();
  speed_.assign(static_cast<std::size_t>(args_.rounds), {});
  for (int round = 0; round < args_.rounds; ++round) run_round(round);
  if (args_.per_cpu) pin_master(-1, cpus_);
  if (summary_) print_summary();
  if (!args_.json.empty()) std::ofstream(args_.json) << all_.dump(2) << "\n";
  return 0;
}

int run_bench(const BenchArgs& args) { return BenchRun(args).run(); }

}  // namespace

void register_bench_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<BenchArgs>();
  auto* cmd = app.add_subcommand("bench", "whole-run benchmark: particle-steps per second");
  cmd->add_option("cases", args->cases,
                  "built-in cases 'contact' and 'full' (N = 1000, phi = 0.56), config files, or "
                  "checkpoint files (*.bin: their state, no packing)");
  cmd->add_option("--set", args->overrides, "override a key in every case (e.g. system.n=10000)");
  cmd->add_option("--threads", args->threads, "thread counts to run (default 1 2)");
  cmd->add_option("--prefetch", args->prefetch,
                  "prefetch modes to run with each thread count: auto, on, off (default: the "
                  "case's run.prefetch); e.g. --prefetch on off on off for an A/B in one process");
  cmd->add_option("--steps", args->steps, "timed steps (default 2000)")->check(CLI::PositiveNumber);
  cmd->add_option("--warmup", args->warmup, "untimed steps first (default 200)");
  cmd->add_option(
         "--particle-steps", args->particle_steps,
         "instead of --steps and --warmup: time this many particle-steps per entry "
         "(steps = this / N, at least 1), after a tenth as many untimed (at least 2 steps)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--rounds", args->rounds,
                  "go through the whole list of cases and thread counts this many times, in turn, "
                  "and end with each entry's median and its ratios (default 1)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--per-cpu", args->per_cpu,
                "run each 1-thread entry once on every CPU the process may use, pinned to it; "
                "the summary gives each multi-thread entry's ratio to the mean of those");
  cmd->add_flag("--per-thread", args->per_thread,
                "under each entry of several threads, a line per thread: its microseconds per "
                "step in the drift, the pair pass and the particle pass, and its waits");
  cmd->add_option("--json", args->json, "also write the results as JSON");
  cmd->callback([args, &exit_code]() { exit_code = run_bench(*args); });
}

}  // namespace densa::app
