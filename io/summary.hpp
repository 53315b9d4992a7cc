// summary.json and velocity_correlation.csv.
//   steady.<quantity> = {mean, err, err_naive, plateau, level, blocks, independent_blocks,
//   samples, undefined, window: [g0, g1]}: the mean of every defined thermo row in the steady
//   window and its blocking error (engine/observables/steady_average.hpp); window the strains of
//   the first and last row used; null where there is no data. config (as run); version; timings;
//   effective temperatures F_a^2 tau_p and F_a^4 tau_p (the paper's collapse variables);
//   velocity_correlation {samples, xi, file} (null when not fitted / not written); warnings.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/observables/thermo.hpp"
#include "engine/observables/velocity_correlation.hpp"
#include "engine/parallel/kernel_timers.hpp"
#include "engine/parameters.hpp"

namespace densa::io {

// The threads' waits for one another in the force pass (engine::TeamWaits), as summary.json's
// timings.team_waits and `densa bench --json`'s team_waits give them: seconds after the opening
// (the drift), after the pair pass and at the region's end, summed over the threads; the team's
// seconds in the force regions; and the share of those that was waiting.
nlohmann::json team_waits_json(const engine::TeamWaits& waits);
// Each thread's time in the parts of the force pass (engine::ThreadPhases), seconds: an array
// with one object per thread of a team of `team` (opening, pairs, particles, wait_after_opening,
// wait_after_pairs, wait_at_end); empty for one thread. `now` minus `before`, thread by thread.
nlohmann::json thread_phases_json(const std::vector<engine::ThreadPhases>& now,
                                  const std::vector<engine::ThreadPhases>& before, int team);

// What the earlier processes that stepped a run (the run and its resumes before this one) spent,
// summed; carried by the checkpoint (io/checkpoint.hpp).
struct TimingTotals {
  std::int64_t processes = 0;
  std::int64_t steps = 0;
  std::int64_t neighbor_builds = 0;
  double loop_seconds = 0.0;
  engine::KernelTimers kernels;
  engine::TeamWaits team_waits;
};

struct RunTimings {
  std::int64_t steps = 0;  // steps taken by this process
  double loop_seconds = 0.0;
  std::int64_t particles = 0;
  int threads = 1;
  std::int64_t neighbor_builds = 0;
  double load_imbalance = 0.0;       // pair pass: slowest thread / mean - 1
  std::vector<double> pair_shares;   // each thread's share of the pair list at the end
  std::int64_t pair_rebalances = 0;  // how often those shares were moved (PairRanges)
  engine::TeamWaits team_waits;      // the threads' waits for one another in the force pass
  nlohmann::json thread_phases = nlohmann::json::array();  // thread_phases_json
  std::string prefetch = "auto";  // run.prefetch, and what it did at the last step:
  bool prefetch_partners = false, prefetch_records = false;
  engine::KernelTimers kernels;
  TimingTotals earlier;  // the processes before this one (a resumed run)
  // The whole run's: this process's and the earlier ones' added.
  TimingTotals totals() const;
  double particle_steps_per_second() const {
    return loop_seconds > 0
               ? static_cast<double>(steps) * static_cast<double>(particles) / loop_seconds
               : 0.0;
  }
};

struct SteadyWindow {
  double start = 0.0;                             // analysis.steady_start, or half the run
  std::vector<std::size_t> rows;                  // the rows at or after `start`
  std::optional<std::pair<double, double>> span;  // clock of the first and last; none if empty
};

// The thermo rows from steady_start (negative: half of the last row's strain) to the end; in
// time rather than strain when shear.rate = 0.
SteadyWindow steady_window(const engine::Parameters& p,
                           const std::vector<engine::ThermoSample>& rows);

// summary.json's timings are the whole run's (TimingTotals over every process, with
// `processes` their number); the thread count, the load imbalance, the pair shares, the
// rebalances, the thread phases and the prefetch are those of the last process.
nlohmann::json make_summary(const engine::Parameters& p,
                            const std::vector<engine::ThermoSample>& rows,
                            const engine::VelocityCorrelation& corr, const RunTimings& timings,
                            const std::string& status);

// Atomic write (tmp + rename).
void write_text_file(const std::filesystem::path& file, const std::string& text);

void write_velocity_correlation(const std::filesystem::path& file,
                                const engine::VelocityCorrelation& corr);

}  // namespace densa::io
