#include "app/run_console.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <string>
#include <utility>

#include "app/steady_report.hpp"

namespace densa::app {

void print_thermo_header(std::ostream& log) {
  log << fmt::format("{:>10} {:>10} {:>10} {:>10} {:>10} {:>11} {:>8} {:>8} {:>10} {:>10}\n",
                     "step", "strain", "eta_r", "eta_r_c", "eta_r_h", "pressure", "z", "mu",
                     "theta_s", "max_ovl");
}

void print_thermo(std::ostream& log, const engine::ThermoSample& s) {
  const std::string line = fmt::format(
      "{:>10} {:>10.4f} {:>10.4g} {:>10.4g} {:>10.4g} {:>11.4g} {:>8.3f} {:>8.4f} {:>10.4g} "
      "{:>10.3g}\n",
      s.step, s.strain, s.eta_r, s.eta_r_contact, s.eta_r_hydro, s.pressure, s.z, s.mu, s.theta_s,
      s.max_overlap);
  log << mark_undefined(line);
  log.flush();
}

void print_end_summary(std::ostream& log, const io::RunTimings& t, const nlohmann::json& summary) {
  const auto& k = t.kernels;
  const double total = std::max(t.loop_seconds, 1e-12);
  log << fmt::format("\nLoop time {:.3f} s on {} threads for {} steps with {} particles\n",
                     t.loop_seconds, t.threads, t.steps, t.particles);
  if (t.earlier.processes > 0) {
    const io::TimingTotals all = t.totals();
    log << fmt::format("The whole run, over {} processes: {} steps in {:.3f} s\n", all.processes,
                       all.steps, all.loop_seconds);
  }
  log << fmt::format("Performance: {:.4g} steps/s, {:.4g} particle-steps/s, {} neighbour builds\n",
                     static_cast<double>(t.steps) / total, t.particle_steps_per_second(),
                     t.neighbor_builds);
  log << fmt::format("Load imbalance of the pair pass between threads: {:.1f} %\n",
                     100.0 * t.load_imbalance);
  const engine::TeamWaits& w = t.team_waits;
  if (w.team_seconds > 0.0)
    log << fmt::format(
        "Threads waiting for one another: {:.1f} % of their time in the force pass (after the "
        "drift {:.1f} %, after the pair pass {:.1f} %, at its end {:.1f} %)\n",
        100.0 * w.share(), 100.0 * w.after_opening / w.team_seconds,
        100.0 * w.after_pairs / w.team_seconds, 100.0 * w.at_end / w.team_seconds);
  if (t.pair_shares.size() > 1)
    log << fmt::format("Pair list split between threads: {:.3f} (rebalanced {} times)\n",
                       fmt::join(t.pair_shares, " / "), t.pair_rebalances);
  log << fmt::format("Prefetch ({}): partners and particle fields {}, pair records {}\n",
                     t.prefetch, t.prefetch_partners ? "on" : "off",
                     t.prefetch_records ? "on" : "off");
  log << "Section  |   time (s) |  %total\n";
  const std::pair<const char*, double> rows[] = {
      {"Neigh", k.neighbor},  {"Pair", k.pair},     {"Reduce", k.reduce},
      {"Integ", k.integrate}, {"Output", k.output}, {"Other", std::max(0.0, total - k.total())}};
  for (const auto& [name, s] : rows)
    log << fmt::format("{:<8} | {:>10.4f} | {:>7.2f}\n", name, s, 100.0 * s / total);
  log << "(Integ: the drift of each batch's first step only; the particle pass takes every other "
         "step's drift, counted in Reduce)\n";
  print_steady_state(log, summary);
  log.flush();
}

}  // namespace densa::app
