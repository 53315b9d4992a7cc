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

std::vector<BenchRatios> bench_ratios(const std::vector<BenchEntry>& entries,
                                      const std::vector<std::vector<double>>& speed) {
  std::vector<BenchRatios> out(entries.size());
  for (const auto& round : speed)
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const BenchEntry& me = entries[e];
      double one = 0.0;
      int ones = 0;
      for (std::size_t o = 0; o < entries.size(); ++o) {
        const BenchEntry& other = entries[o];
        if (me.case_index > 0 && other.case_index == 0 && other.threads == me.threads &&
            other.mode == me.mode && other.cpu == me.cpu)
          out[e].to_first_case.push_back(round[e] / round[o]);
        if (me.threads > 1 && other.case_index == me.case_index && other.threads == 1 &&
            other.mode == me.mode) {
          one += round[o];
          ++ones;
        }
      }
      if (ones > 0) out[e].to_one_thread.push_back(round[e] / (one / ones));
    }
  return out;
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

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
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

// After several rounds (or pinned entries), per entry: the median speed and its spread over the
// rounds, and the medians of the ratios of bench_ratios().
void print_round_summary(const std::vector<std::string>& cases,
                         const std::vector<std::unique_ptr<engine::Simulation>>& sims,
                         const std::vector<BenchEntry>& entries,
                         const std::vector<std::vector<double>>& speed) {
  const std::size_t rounds = speed.size();
  std::cout << fmt::format(
      "\nOver {} round{} (median [min, max]):\n{:<14} {:>7} {:>3} {:>4} {:>4} {:>27} {:>23} "
      "{:>23}\n",
      rounds, rounds > 1 ? "s" : "", "case", "N", "thr", "pf", "cpu", "part-steps/s",
      "/ first case", "/ 1 thread");
  auto spread = [](const std::vector<double>& v, const char* format) {
    if (v.empty()) return std::string("-");
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return fmt::format(fmt::runtime(format), median(v), *lo, *hi);
  };
  const std::vector<BenchRatios> ratios = bench_ratios(entries, speed);
  for (std::size_t e = 0; e < entries.size(); ++e) {
    const BenchEntry& me = entries[e];
    std::vector<double> v;
    for (const auto& round : speed) v.push_back(round[e]);
    std::cout << fmt::format(
        "{:<14} {:>7} {:>3} {:>4} {:>4} {:>27} {:>23} {:>23}\n", case_label(cases[me.case_index]),
        sims[me.case_index]->params().system.n, me.threads, engine::prefetch_mode_name(me.mode),
        me.cpu >= 0 ? std::to_string(me.cpu) : "all", spread(v, "{:.4g} [{:.4g}, {:.4g}]"),
        spread(ratios[e].to_first_case, "{:.3f} [{:.3f}, {:.3f}]"),
        spread(ratios[e].to_one_thread, "{:.3f} [{:.3f}, {:.3f}]"));
  }
}

int run_bench(const BenchArgs& args) {
  for (int t : args.threads) check_thread_count(t, 1, "--threads");  // before any packing
  if (!args.threads.empty()) {
    const std::string w = oversubscription_warning(
        *std::max_element(args.threads.begin(), args.threads.end()), available_cpus());
    if (!w.empty()) std::cerr << "densa bench: " << w << "\n";
  }
  std::vector<engine::PrefetchMode> prefetch_modes;  // checked before any packing
  for (const auto& m : args.prefetch) prefetch_modes.push_back(engine::prefetch_mode_from(m));
  const std::vector<int> cpus = args.per_cpu ? allowed_cpus() : std::vector<int>{};
  if (args.per_cpu && cpus.empty()) throw InputError("--per-cpu: this process may run on no CPU");
  // Several rounds, or pinned entries, compare entries in one summary: all cases stay loaded.
  // Otherwise one case at a time (its peak RSS is then its own, plus the earlier ones').
  const bool summary = args.rounds > 1 || args.per_cpu;
  nlohmann::json all = nlohmann::json::array();
  std::cout << fmt::format(
      "{:<14} {:>7} {:>5} {:>3} {:>4} {:>11} {:>13} {:>11} {:>12} {:>9} | {:>6} {:>6} {:>6} "
      "{:>6} {:>6}{}\n",
      "case", "N", "phi", "thr", "pf", "steps/s", "part-steps/s", "cpu-s/strain", "pair-eval/s",
      "RSS MiB", "neigh%", "pair%", "reduce%", "integ%", "wait%", summary ? " | round cpu" : "");
  std::vector<std::unique_ptr<engine::Simulation>> sims(args.cases.size());
  std::vector<BenchEntry> entries;
  auto add_entries = [&](std::size_t ci) {
    std::vector<engine::PrefetchMode> modes = prefetch_modes;
    if (modes.empty()) modes.push_back(sims[ci]->forces().prefetch().mode());
    for (int t : args.threads)
      for (engine::PrefetchMode mode : modes) {
        if (t == 1 && args.per_cpu) {
          for (int cpu : cpus) entries.push_back({ci, t, mode, cpu});
        } else {
          entries.push_back({ci, t, mode, -1});
        }
      }
  };
  if (summary) {
    for (std::size_t ci = 0; ci < args.cases.size(); ++ci) {
      sims[ci] = load_case(args.cases[ci], args);
      add_entries(ci);
    }
    // The OpenMP team is made now, on every CPU, so that pinning the master for a 1-thread
    // entry later does not pin the other threads with it.
    if (args.per_cpu) {
      omp_set_num_threads(*std::max_element(args.threads.begin(), args.threads.end()));
#pragma omp parallel
      {}
    }
  }
  std::vector<std::vector<double>> speed(static_cast<std::size_t>(args.rounds));
  for (int round = 0; round < args.rounds; ++round) {
    std::size_t next = 0;  // the entry this round runs next
    for (std::size_t ci = 0; ci < args.cases.size(); ++ci) {
      // One packing per case (or a checkpoint's state); each entry continues the same run.
      if (!summary) {
        sims[ci] = load_case(args.cases[ci], args);
        add_entries(ci);
      }
      engine::Simulation& sim = *sims[ci];
      const engine::Parameters& p = sim.params();
      for (; next < entries.size() && entries[next].case_index == ci; ++next) {
        const BenchEntry& e = entries[next];
        if (args.per_cpu) pin_master(e.cpu, cpus);
        sim.set_prefetch(e.mode);
        auto j = bench_one(args.cases[ci], sim, e.threads, args);
        const double s = j["seconds"].get<double>();
        const auto& k = j["kernels"];
        std::cout << fmt::format(
            "{:<14} {:>7} {:>5.3f} {:>3} {:>4} {:>11.4g} {:>13.4g} {:>11.4g} {:>12.4g} {:>9.1f} | "
            "{:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f}{}\n",
            case_label(args.cases[ci]), p.system.n, p.system.phi, e.threads, p.run.prefetch,
            j["steps_per_second"].get<double>(), j["particle_steps_per_second"].get<double>(),
            j["cpu_seconds_per_strain"].get<double>(),
            j["pair_evaluations_per_second"].get<double>(), j["peak_rss_mib"].get<double>(),
            100 * k["neighbor"].get<double>() / s, 100 * k["pair"].get<double>() / s,
            100 * k["reduce"].get<double>() / s, 100 * k["integrate"].get<double>() / s,
            100 * j["team_wait_share"].get<double>(),
            summary ? fmt::format(" | {:>5} {:>3}", round + 1,
                                  e.cpu >= 0 ? std::to_string(e.cpu) : "all")
                    : "");
        if (args.per_thread) print_thread_phases(j, j["steps"].get<double>());
        std::cout.flush();
        speed[static_cast<std::size_t>(round)].push_back(
            j["particle_steps_per_second"].get<double>());
        if (summary) {
          j["round"] = round + 1;
          j["cpu"] = e.cpu;                  // where it was pinned (-1: not pinned)
          j["ran_on_cpu"] = sched_getcpu();  // where the master thread ended
        }
        all.push_back(j);
      }
      if (!summary) sims[ci].reset();
    }
  }
  if (args.per_cpu) pin_master(-1, cpus);
  if (summary) print_round_summary(args.cases, sims, entries, speed);
  if (!args.json.empty()) std::ofstream(args.json) << all.dump(2) << "\n";
  return 0;
}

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
