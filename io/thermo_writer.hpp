// thermo.csv: one header row, one row per thermo sample (pandas-readable; an undefined value is
// NaN): the step count, then the columns of engine::thermo_columns(). On resume the file is
// truncated after the last row at or before the checkpoint's step, then appended.
#pragma once

#include <filesystem>
#include <fstream>

#include "engine/observables/thermo.hpp"

namespace densa::io {

class ThermoWriter {
 public:
  // Creates the file with its header (fresh run).
  static ThermoWriter create(const std::filesystem::path& file);
  // Keeps the rows of steps <= `step`, drops the rest, appends from there.
  static ThermoWriter resume(const std::filesystem::path& file, std::int64_t step);

  // Appends the row of `s`; returns the sample as the file holds it (each value rounded to the
  // 10 significant digits written), so that statistics of the rows kept in memory are those of
  // the file, before and after a resume alike.
  engine::ThermoSample write(const engine::ThermoSample& s);

 private:
  explicit ThermoWriter(const std::filesystem::path& file, std::ios::openmode mode);
  std::ofstream out_;
};

// Reads thermo.csv back (resume: the steady-state statistics need the earlier rows).
std::vector<engine::ThermoSample> read_thermo(const std::filesystem::path& file);

}  // namespace densa::io
