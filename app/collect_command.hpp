// `densa collect DIR [--out FILE.csv] [--by-state]`: the table of a sweep directory, one row per
// run (docs/sweeps.md, "Collecting the results"):
//   dir, every varied key (its full name, e.g. system.phi), seed, status (done | running |
//   interrupted | failed | not started), exit_code (failed runs), strain (the last thermo row),
//   and <q>_mean, <q>_err, <q>_plateau (true, false: the error bar is a lower bound) for every
//   steady quantity of summary.json, and xi_mean, xi_err for the velocity correlation length
//   (no error of its own).
// --by-state: one row per state point (the varied values without the seed): runs, seeds (the
// done runs averaged), and for each quantity the mean over those seeds and its standard error
// (sample standard deviation / sqrt(seeds); NaN below two seeds), without plateau columns.
// Numbers are written exactly (shortest round-trip form); no data is NaN, which pandas reads as
// a missing value.
#pragma once

#include <string>

namespace densa::app {

struct CollectArgs {
  std::string dir;
  std::string out;  // empty: stdout
  bool by_state = false;
};

int collect_command(const CollectArgs& args);

// The CSV text collect_command writes.
std::string collect_table(const std::string& dir, bool by_state);

}  // namespace densa::app
