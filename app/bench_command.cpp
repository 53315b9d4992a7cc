#include "app/bench_command.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.hpp"
#include "engine/errors.hpp"
#include "engine/pair_forces.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"

namespace densa::app {

// The cases of issue "Speed": the paper's system (N = 1000, phi = 0.56, dt = 2e-3) with contact
// + drag only, and with the full model (friction, lubrication, drag, 30 % active;
// bench/full_model.toml is the same physics as a config file).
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
  std::string json;
};

// A case ending in .bin is a checkpoint (densa run writes one): its state, without packing.
bool is_checkpoint_case(const std::string& name) {
  return name.size() > 4 && name.compare(name.size() - 4, 4, ".bin") == 0;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// Times `args.steps` steps of `sim` (continuing its run) with `threads` threads.
nlohmann::json bench_one(const std::string& name, engine::Simulation& sim, int threads,
                         const BenchArgs& args) {
  const engine::Parameters& p = sim.params();
  omp_set_num_threads(threads);
  // As in a run between outputs: no pair detail (docs/performance.md).
  sim.set_pair_detail(false);
  sim.run_steps(args.warmup);
  sim.reset_load_balance();
  const engine::KernelTimers before = sim.timers();
  const auto builds_before = sim.neighbor_builds();
  const double strain0 = sim.strain();
  const double t0 = omp_get_wtime();
  sim.run_steps(args.steps);
  const double seconds = omp_get_wtime() - t0;
  const auto& now = sim.timers();
  const double n = static_cast<double>(p.system.n);
  const double steps = static_cast<double>(args.steps);
  std::size_t interacting = 0;
  for (auto s : sim.forces().pair_forces().state) interacting += s != engine::kPairApart;
  const double pair_s = now.pair - before.pair;
  nlohmann::json j = {{"case", name},
                      {"n", p.system.n},
                      {"phi", p.system.phi},
                      {"threads", threads},
                      {"prefetch", p.run.prefetch},
                      {"steps", args.steps},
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
                      {"load_imbalance", sim.forces().pair_load_imbalance()},
                      {"pair_shares", sim.forces().pair_shares()},
                      {"peak_rss_mib", peak_rss_mib()},
                      {"kernels",
                       {{"neighbor", now.neighbor - before.neighbor},
                        {"pair", pair_s},
                        {"reduce", now.reduce - before.reduce},
                        {"integrate", now.integrate - before.integrate}}}};
  return j;
}

int run_bench(const BenchArgs& args) {
  std::vector<engine::PrefetchMode> prefetch_modes;  // checked before any packing
  for (const auto& m : args.prefetch) prefetch_modes.push_back(engine::prefetch_mode_from(m));
  nlohmann::json all = nlohmann::json::array();
  std::cout << fmt::format(
      "{:<10} {:>7} {:>5} {:>3} {:>4} {:>11} {:>13} {:>11} {:>12} {:>9} | {:>6} {:>6} {:>6} "
      "{:>6}\n",
      "case", "N", "phi", "thr", "pf", "steps/s", "part-steps/s", "cpu-s/strain", "pair-eval/s",
      "RSS MiB", "neigh%", "pair%", "reduce%", "integ%");
  for (const auto& c : args.cases) {
    // One packing per case (or a checkpoint's state); each thread count continues the same run.
    std::unique_ptr<engine::Simulation> owned;
    if (is_checkpoint_case(c)) {
      if (!args.overrides.empty())
        throw InputError(fmt::format("--set cannot change the physics of checkpoint case {}", c));
      owned = io::read_checkpoint(c).sim;
    } else {
      const engine::Parameters p = bench_case_params(c, args.overrides);
      engine::Simulation::validate(p);
      owned = std::make_unique<engine::Simulation>(p);
    }
    engine::Simulation& sim = *owned;
    const engine::Parameters& p = sim.params();
    std::vector<engine::PrefetchMode> modes = prefetch_modes;
    if (modes.empty()) modes.push_back(sim.forces().prefetch());
    for (int t : args.threads)
      for (engine::PrefetchMode mode : modes) {
        sim.set_prefetch(mode);
        const auto j = bench_one(c, sim, t, args);
        const double s = j["seconds"].get<double>();
        const auto& k = j["kernels"];
        std::cout << fmt::format(
            "{:<10} {:>7} {:>5.3f} {:>3} {:>4} {:>11.4g} {:>13.4g} {:>11.4g} {:>12.4g} {:>9.1f} | "
            "{:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f}\n",
            c.size() > 10 ? c.substr(c.size() - 10) : c, p.system.n, p.system.phi, t,
            p.run.prefetch, j["steps_per_second"].get<double>(),
            j["particle_steps_per_second"].get<double>(), j["cpu_seconds_per_strain"].get<double>(),
            j["pair_evaluations_per_second"].get<double>(), j["peak_rss_mib"].get<double>(),
            100 * k["neighbor"].get<double>() / s, 100 * k["pair"].get<double>() / s,
            100 * k["reduce"].get<double>() / s, 100 * k["integrate"].get<double>() / s);
        std::cout.flush();
        all.push_back(j);
      }
  }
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
  cmd->add_option("--json", args->json, "also write the results as JSON");
  cmd->callback([args, &exit_code]() { exit_code = run_bench(*args); });
}

}  // namespace densa::app
