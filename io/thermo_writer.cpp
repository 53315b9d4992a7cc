#include "io/thermo_writer.hpp"

#include <fmt/format.h>

#include <sstream>

#include "engine/errors.hpp"

namespace densa::io {

namespace {
std::string header() {
  std::string h;
  const auto& cols = engine::thermo_columns();
  for (std::size_t k = 0; k < cols.size(); ++k) h += (k ? "," : "") + cols[k];
  return h + "\n";
}

engine::ThermoSample parse_row(const std::string& line) {
  // Columns are written in thermo_columns() order; fill a sample through the same accessor.
  engine::ThermoSample s;
  std::stringstream ss(line);
  std::string cell;
  std::vector<double> values;
  while (std::getline(ss, cell, ',')) values.push_back(std::stod(cell));
  const auto& cols = engine::thermo_columns();
  if (values.size() != cols.size()) throw std::runtime_error("bad thermo row");
  for (std::size_t k = 0; k < values.size(); ++k) engine::thermo_field(s, k) = values[k];
  return s;
}
}  // namespace

ThermoWriter::ThermoWriter(const std::filesystem::path& file, std::ios::openmode mode)
    : out_(file, mode) {
  if (!out_) throw InputError(fmt::format("cannot write '{}'", file.string()));
}

ThermoWriter ThermoWriter::create(const std::filesystem::path& file) {
  ThermoWriter w(file, std::ios::out | std::ios::trunc);
  w.out_ << header();
  w.out_.flush();
  return w;
}

std::vector<engine::ThermoSample> read_thermo(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("cannot read '{}'", file.string()));
  std::string line;
  std::getline(in, line);
  if (line + "\n" != header())
    throw InputError(
        fmt::format("'{}' does not have the thermo.csv header of this version", file.string()));
  std::vector<engine::ThermoSample> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      rows.push_back(parse_row(line));
    } catch (const std::exception&) {
      break;  // a row cut by a kill: drop it and everything after
    }
  }
  return rows;
}

ThermoWriter ThermoWriter::resume(const std::filesystem::path& file, double strain) {
  std::vector<engine::ThermoSample> rows;
  if (std::filesystem::exists(file)) rows = read_thermo(file);
  // Rewrite the kept rows atomically, then append.
  const auto tmp = file.string() + ".tmp";
  {
    ThermoWriter w = create(tmp);
    for (const auto& r : rows)
      if (r.strain <= strain + 1e-9) w.write(r);
  }
  std::filesystem::rename(tmp, file);
  return ThermoWriter(file, std::ios::out | std::ios::app);
}

void ThermoWriter::write(const engine::ThermoSample& s) {
  const auto& cols = engine::thermo_columns();
  std::string line;
  for (std::size_t k = 0; k < cols.size(); ++k)
    line += fmt::format("{}{}", k ? "," : "", engine::thermo_value(s, k));
  out_ << line << '\n';
  out_.flush();
}

}  // namespace densa::io
