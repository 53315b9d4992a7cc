#include "io/summary.hpp"

#include <fmt/format.h>

#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include "engine/errors.hpp"
#include "engine/observables/steady_average.hpp"
#include "io/config.hpp"
#include "io/csv_number.hpp"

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
  // The run's clock: strain, or time when shear.rate = 0 (the strain stays 0).
  auto clock = [&](const engine::ThermoSample& r) {
    return p.shear.rate > 0.0 ? r.strain : r.time;
  };
  SteadyWindow w;
  const double last = rows.empty() ? 0.0 : clock(rows.back());
  w.start = p.analysis.steady_start >= 0.0 ? p.analysis.steady_start : 0.5 * last;
  for (std::size_t r = 0; r < rows.size(); ++r)
    if (clock(rows[r]) >= w.start - 1e-12) w.rows.push_back(r);
  if (!w.rows.empty()) w.span = {{clock(rows[w.rows.front()]), clock(rows[w.rows.back()])}};
  return w;
}

namespace {
nlohmann::json or_null(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json steady_entry(const engine::SteadyAverage& a, const SteadyWindow& w) {
  const engine::BlockingError& e = a.error;
  nlohmann::json level = nullptr, blocks = nullptr, independent = nullptr;
  if (e.level) {
    level = *e.level;
    blocks = e.blocks();
    if (e.plateau) independent = e.blocks();
  }
  return {{"mean", or_null(a.mean)},
          {"err", or_null(e.err)},
          {"err_naive", or_null(e.err_naive)},
          {"plateau", e.plateau},
          {"level", level},
          {"blocks", blocks},
          {"independent_blocks", independent},
          {"samples", a.samples},
          {"undefined", a.undefined},
          {"window", w.span ? nlohmann::json::array({w.span->first, w.span->second})
                            : nlohmann::json(nullptr)}};
}
// The steady mean and error of each thermo column but the clock, and the columns whose blocking
// error reached no plateau or that have undefined (NaN) rows.
struct SteadyColumns {
  nlohmann::json entries = nlohmann::json::object();
  std::vector<std::string> no_plateau, undefined;
};

SteadyColumns steady_columns(const std::vector<engine::ThermoSample>& rows, const SteadyWindow& w,
                             int min_blocks) {
  SteadyColumns s;
  const auto& cols = engine::thermo_columns();
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (cols[c] == "strain" || cols[c] == "time" || cols[c] == "step") continue;  // the clock
    std::vector<double> x;
    x.reserve(w.rows.size());
    for (std::size_t r : w.rows) x.push_back(engine::thermo_value(rows[r], c));
    const auto a = engine::steady_average(x, min_blocks);
    s.entries[cols[c]] = steady_entry(a, w);
    if (a.error.err && !a.error.plateau) s.no_plateau.push_back(cols[c]);
    if (a.undefined > 0)
      s.undefined.push_back(fmt::format("{} ({} of {})", cols[c], a.undefined, x.size()));
  }
  return s;
}

// The warnings about the steady window and its averages.
void add_steady_warnings(const engine::Parameters& p, const std::vector<engine::ThermoSample>& rows,
                         const SteadyWindow& w, int min_blocks, const SteadyColumns& s,
                         std::vector<std::string>& warnings) {
  if (!w.span) {
    warnings.push_back(fmt::format(
        "no thermo row in the steady window ({} >= {:.6g}; the run ends at {:.6g}): no "
        "steady-state averages",
        p.shear.rate > 0.0 ? "strain" : "time", w.start,
        rows.empty() ? 0.0 : (p.shear.rate > 0.0 ? rows.back().strain : rows.back().time)));
  } else if (static_cast<std::int64_t>(w.rows.size()) < min_blocks) {
    warnings.push_back(fmt::format(
        "the steady window [{:.6g}, {:.6g}] holds {} thermo row(s), fewer than analysis.blocks = "
        "{}: no error bars",
        w.span->first, w.span->second, w.rows.size(), min_blocks));
  }
  if (!s.no_plateau.empty())
    warnings.push_back(fmt::format(
        "the blocking error reached no plateau for {}: the steady window is too short for their "
        "correlation and their err is a lower bound (run longer, or compare independent seeds)",
        fmt::join(s.no_plateau, ", ")));
  if (!s.undefined.empty())
    warnings.push_back(fmt::format("undefined (NaN) rows left out of the averages: {}",
                                   fmt::join(s.undefined, ", ")));
}

// c(r)'s entry: its samples, the correlation length xi fitted from r = 2 a_s, its file; with a
// warning when either is missing.
nlohmann::json velocity_correlation_entry(const engine::Parameters& p,
                                          const engine::VelocityCorrelation& corr,
                                          std::vector<std::string>& warnings) {
  const double a_s = std::min(p.system.radius_small, p.system.radius_large);
  const std::optional<double> xi =
      corr.samples() > 0 ? corr.fit_length(2.0 * a_s) : std::optional<double>{};
  nlohmann::json entry = {
      {"samples", corr.samples()},
      {"xi", or_null(xi)},
      {"file", corr.samples() > 0 ? nlohmann::json("velocity_correlation.csv") : nullptr}};
  if (p.analysis.correlation_every > 0.0 && corr.samples() == 0)
    warnings.push_back(
        "no c(r) sample in the steady window: velocity_correlation.csv is not written and xi is "
        "null");
  else if (corr.samples() > 0 && !xi)
    warnings.push_back(fmt::format(
        "xi is null: c(r) from r = 2 a_s = {:.3g} gives fewer than 3 bins above 5 % of its first "
        "value for the exponential fit",
        2.0 * a_s));
  return entry;
}

// The timings of every process that stepped the run, with this one's team and balance.
nlohmann::json timings_entry(const RunTimings& t) {
  const TimingTotals all = t.totals();
  const auto& k = all.kernels;
  const double seconds = all.loop_seconds;
  return {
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
}

}  // namespace

nlohmann::json make_summary(const engine::Parameters& p,
                            const std::vector<engine::ThermoSample>& rows,
                            const engine::VelocityCorrelation& corr, const RunTimings& t,
                            const std::string& status) {
  nlohmann::json j;
  j["version"] = DENSA_VERSION;
  j["status"] = status;
  std::vector<std::string> warnings;
  const SteadyWindow w = steady_window(p, rows);
  const int min_blocks = static_cast<int>(p.analysis.blocks);
  const SteadyColumns steady = steady_columns(rows, w, min_blocks);
  j["steady"] = steady.entries;
  add_steady_warnings(p, rows, w, min_blocks, steady, warnings);
  j["config"] = config_to_json(p);
  j["effective_temperature"] = {{"Fa2_tau", p.active.force * p.active.force * p.active.persistence},
                                {"Fa4_tau", std::pow(p.active.force, 4) * p.active.persistence}};
  j["velocity_correlation"] = velocity_correlation_entry(p, corr, warnings);
  j["warnings"] = warnings;
  j["timings"] = timings_entry(t);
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
  // c and c / <|u|^2> are NaN in a bin without pairs (and c_normalized without motion).
  const double msq = corr.mean_square();
  for (int b = 0; b < corr.bins(); ++b)
    s += fmt::format(
        "{},{},{},{:.0f}\n", csv_number(corr.bin_centre(b), 6), csv_number(corr.value(b), 8),
        csv_number(msq > 0 ? corr.value(b) / msq : std::nan(""), 8), corr.pair_count(b));
  write_text_file(file, s);
}

}  // namespace densa::io
