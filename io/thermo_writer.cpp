#include "io/thermo_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>

#include "engine/errors.hpp"
#include "io/csv_number.hpp"

namespace densa::io {

namespace {
std::string header() {
  std::string h = "step";
  for (const auto& c : engine::thermo_columns()) h += "," + c;
  return h + "\n";
}

// The file's columns after `step`, as indices into thermo_columns(); from its header line. A
// file written before a column was added lacks it: that column reads as NaN (no data).
// std::nullopt when a name is not a column of this version, or one is repeated.
std::optional<std::vector<std::size_t>> columns_of_header(const std::string& line) {
  const auto& cols = engine::thermo_columns();
  std::stringstream ss(line);
  std::string name;
  if (!std::getline(ss, name, ',') || name != "step") return std::nullopt;
  std::vector<std::size_t> out;
  while (std::getline(ss, name, ',')) {
    const auto it = std::find(cols.begin(), cols.end(), name);
    if (it == cols.end()) return std::nullopt;
    const auto k = static_cast<std::size_t>(it - cols.begin());
    if (std::find(out.begin(), out.end(), k) != out.end()) return std::nullopt;
    out.push_back(k);
  }
  return out;
}

// Columns are in thermo_columns() order unless `file_columns` says otherwise (columns_of_header);
// fill a sample through the same accessor.
engine::ThermoSample parse_row(const std::string& line,
                               const std::vector<std::size_t>* file_columns = nullptr) {
  engine::ThermoSample s;
  std::stringstream ss(line);
  std::string cell;
  if (!std::getline(ss, cell, ',')) throw std::runtime_error("bad thermo row");
  std::size_t used = 0;
  s.step = std::stoll(cell, &used);
  if (used != cell.size()) throw std::runtime_error("bad thermo row");
  std::vector<double> values;
  while (std::getline(ss, cell, ',')) {
    // strtod, not stod: a subnormal value (ERANGE) is a value, not an error.
    char* end = nullptr;
    values.push_back(std::strtod(cell.c_str(), &end));
    if (cell.empty() || end != cell.c_str() + cell.size())
      throw std::runtime_error("bad thermo row");
  }
  const auto& cols = engine::thermo_columns();
  if (file_columns == nullptr) {
    if (values.size() != cols.size()) throw std::runtime_error("bad thermo row");
    for (std::size_t k = 0; k < values.size(); ++k) engine::thermo_field(s, k) = values[k];
    return s;
  }
  if (values.size() != file_columns->size()) throw std::runtime_error("bad thermo row");
  for (std::size_t k = 0; k < cols.size(); ++k)
    engine::thermo_field(s, k) = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < values.size(); ++k)
    engine::thermo_field(s, (*file_columns)[k]) = values[k];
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
  const auto file_columns = columns_of_header(line);
  if (!file_columns || file_columns->empty() || (*file_columns)[0] != 0)
    throw InputError(
        fmt::format("'{}' does not have the thermo.csv header of this version", file.string()));
  std::vector<engine::ThermoSample> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      rows.push_back(parse_row(line, &*file_columns));
    } catch (const std::exception&) {
      break;  // a row cut by a kill: drop it and everything after
    }
  }
  return rows;
}

ThermoWriter ThermoWriter::resume(const std::filesystem::path& file, std::int64_t step) {
  std::vector<engine::ThermoSample> rows;
  if (std::filesystem::exists(file)) rows = read_thermo(file);
  // Rewrite the kept rows atomically, then append.
  const auto tmp = file.string() + ".tmp";
  {
    ThermoWriter w = create(tmp);
    for (const auto& r : rows)
      if (r.step <= step) w.write(r);
  }
  std::filesystem::rename(tmp, file);
  return ThermoWriter(file, std::ios::out | std::ios::app);
}

engine::ThermoSample ThermoWriter::write(const engine::ThermoSample& s) {
  const auto& cols = engine::thermo_columns();
  std::string line = fmt::format("{}", s.step);
  for (std::size_t k = 0; k < cols.size(); ++k)
    line += ',' + csv_number(engine::thermo_value(s, k), 10);
  out_ << line << '\n';
  out_.flush();
  return parse_row(line);
}

}  // namespace densa::io
