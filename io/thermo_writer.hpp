// thermo.csv: one header row, one row per thermo sample (pandas-readable), each number in its
// shortest form that reads back to the same double: a resumed run reads its earlier rows back
// for the steady-state statistics, which are then those of the run without interruption to the
// bit. On resume the file is truncated after the last row at or before the checkpoint strain,
// then appended.
#pragma once

#include <filesystem>
#include <fstream>

#include "engine/thermo.hpp"

namespace densa::io {

class ThermoWriter {
 public:
  // Creates the file with its header (fresh run).
  static ThermoWriter create(const std::filesystem::path& file);
  // Keeps rows with strain <= `strain` (+ tolerance), drops the rest, appends from there.
  static ThermoWriter resume(const std::filesystem::path& file, double strain);

  void write(const engine::ThermoSample& s);

 private:
  explicit ThermoWriter(const std::filesystem::path& file, std::ios::openmode mode);
  std::ofstream out_;
};

// Reads thermo.csv back (resume: the steady-state statistics need the earlier rows).
std::vector<engine::ThermoSample> read_thermo(const std::filesystem::path& file);

}  // namespace densa::io
