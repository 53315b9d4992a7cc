#include "io/summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>

#include "engine/block_average.hpp"
#include "engine/errors.hpp"
#include "io/config.hpp"

namespace densa::io {

nlohmann::json team_waits_json(const engine::TeamWaits& waits) {
  return {{"after_opening", waits.after_opening},
          {"after_pairs", waits.after_pairs},
          {"at_end", waits.at_end},
          {"team_seconds", waits.team_seconds},
          {"share", waits.share()}};
}

nlohmann::json thread_phases_json(const std::vector<engine::ThreadPhases>& now,
                                  const std::vector<engine::ThreadPhases>& before, int team) {
  nlohmann::json threads = nlohmann::json::array();
  const std::size_t size = team > 1 ? std::min(now.size(), static_cast<std::size_t>(team)) : 0;
  for (std::size_t t = 0; t < size; ++t) {
    const engine::ThreadPhases d =
        now[t].since(t < before.size() ? before[t] : engine::ThreadPhases{});
    threads.push_back({{"opening", d.opening},
                       {"pairs", d.pairs},
                       {"particles", d.particles},
                       {"wait_after_opening", d.wait_after_opening},
                       {"wait_after_pairs", d.wait_after_pairs},
                       {"wait_at_end", d.wait_at_end}});
  }
  return threads;
}

TimingTotals RunTimings::totals() const {
  TimingTotals all = earlier;
  all.processes += 1;
  all.steps += steps;
  all.neighbor_builds += neighbor_builds;
  all.loop_seconds += loop_seconds;
  all.kernels.neighbor += kernels.neighbor;
  all.kernels.pair += kernels.pair;
  all.kernels.reduce += kernels.reduce;
  all.kernels.integrate += kernels.integrate;
  all.kernels.output += kernels.output;
  all.team_waits.after_opening += team_waits.after_opening;
  all.team_waits.after_pairs += team_waits.after_pairs;
  all.team_waits.at_end += team_waits.at_end;
  all.team_waits.team_seconds += team_waits.team_seconds;
  return all;
}

SteadyWindow steady_window(const engine::Parameters& p,
                           const std::vector<engine::ThermoSample>& rows) {
  SteadyWindow w;
  w.end = rows.empty() ? 0.0 : rows.back().strain;
  w.start = p.analysis.steady_start >= 0.0 ? p.analysis.steady_start : 0.5 * w.end;
  return w;
}

nlohmann::json make_summary(const engine::Parameters& p,
                            const std::vector<engine::ThermoSample>& rows,
                            const engine::VelocityCorrelation& corr, const RunTimings& t,
                            const std::string& status) {
  nlohmann::json j;
  j["version"] = DENSA_VERSION;
  j["status"] = status;
  const SteadyWindow w = steady_window(p, rows);
  const auto& cols = engine::thermo_columns();
  nlohmann::json steady = nlohmann::json::object();
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (cols[c] == "strain" || cols[c] == "time") continue;
    std::vector<double> x;
    for (const auto& r : rows)
      if (r.strain >= w.start - 1e-12) x.push_back(engine::thermo_value(r, c));
    const auto e = engine::block_average(x, static_cast<int>(p.analysis.blocks));
    steady[cols[c]] = {{"mean", e.mean},
                       {"err", e.err},
                       {"window", {w.start, w.end}},
                       {"samples", e.samples},
                       {"blocks", e.blocks}};
  }
  j["steady"] = steady;
  j["config"] = config_to_json(p);
  j["effective_temperature"] = {{"Fa2_tau", p.active.force * p.active.force * p.active.persistence},
                                {"Fa4_tau", std::pow(p.active.force, 4) * p.active.persistence}};
  const double a_s = std::min(p.system.radius_small, p.system.radius_large);
  j["velocity_correlation"] = {{"samples", corr.samples()},
                               {"xi", corr.fit_length(2.0 * a_s)},
                               {"file", "velocity_correlation.csv"}};
  const TimingTotals all = t.totals();
  const auto& k = all.kernels;
  const double seconds = all.loop_seconds;
  j["timings"] = {
      {"processes", all.processes},
      {"steps", all.steps},
      {"loop_seconds", seconds},
      {"particle_steps_per_second",
       seconds > 0 ? static_cast<double>(all.steps) * static_cast<double>(t.particles) / seconds
                   : 0.0},
      {"steps_per_second", seconds > 0 ? static_cast<double>(all.steps) / seconds : 0.0},
      {"threads", t.threads},
      {"neighbor_builds", all.neighbor_builds},
      {"load_imbalance", t.load_imbalance},
      {"pair_shares", t.pair_shares},
      {"pair_rebalances", t.pair_rebalances},
      {"team_waits", team_waits_json(all.team_waits)},
      {"thread_phases", t.thread_phases},
      {"prefetch",
       {{"mode", t.prefetch}, {"partners", t.prefetch_partners}, {"records", t.prefetch_records}}},
      {"kernels",
       {{"neighbor", k.neighbor},
        {"pair", k.pair},
        {"reduce", k.reduce},
        {"integrate", k.integrate},
        {"output", k.output},
        {"other", std::max(0.0, seconds - k.total())}}}};
  return j;
}

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  const auto tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(fmt::format("cannot write '{}'", tmp));
    out << text;
  }
  std::filesystem::rename(tmp, file);
}

void write_velocity_correlation(const std::filesystem::path& file,
                                const engine::VelocityCorrelation& corr) {
  std::string s = "r,c,c_normalized,pairs\n";
  const double msq = corr.mean_square();
  for (int b = 0; b < corr.bins(); ++b)
    s += fmt::format("{:.6g},{:.8g},{:.8g},{:.0f}\n", corr.bin_centre(b), corr.value(b),
                     msq > 0 ? corr.value(b) / msq : 0.0, corr.pair_count(b));
  write_text_file(file, s);
}

}  // namespace densa::io
