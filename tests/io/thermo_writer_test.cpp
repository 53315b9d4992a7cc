// thermo.csv (io/thermo_writer.hpp): the step column first, each row read back as the writer
// returned it (subnormal and NaN values included), and a resume keeping the rows up to the
// checkpoint's step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "io/thermo_writer.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/file_bytes.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

TEST(ThermoWriter, UndefinedValuesAreWrittenAsNaNAndReadBack) {
  testing_support::ScratchDir dir("densa_thermo_writer_");
  const auto file = dir.path / "thermo.csv";
  engine::ThermoSample s;
  s.step = 250;
  s.strain = 0.5;
  s.eta_r = 12.25;
  s.mu = std::numeric_limits<double>::quiet_NaN();
  s.theta_s = -std::numeric_limits<double>::quiet_NaN();  // a NaN with its sign bit set
  {
    auto w = io::ThermoWriter::create(file);
    w.write(s);
  }
  const std::string text = testing_support::read_file(file);
  EXPECT_NE(text.find(",12.25,"), std::string::npos) << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  const auto rows = io::read_thermo(file);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(std::isnan(rows[0].mu));
  EXPECT_TRUE(std::isnan(rows[0].theta_s));
  EXPECT_EQ(rows[0].eta_r, 12.25);
}

engine::ThermoSample sample(std::int64_t step) {
  engine::ThermoSample s;
  s.step = step;
  s.strain = 1e-3 * static_cast<double>(step) / 500.0;
  s.eta_r = 1.0 / 3.0;     // more digits than the file keeps
  s.max_overlap = 1e-310;  // subnormal
  s.theta_s = std::numeric_limits<double>::quiet_NaN();
  return s;
}

bool same_bits(const engine::ThermoSample& a, const engine::ThermoSample& b) {
  for (std::size_t k = 0; k < engine::thermo_columns().size(); ++k) {
    const double x = engine::thermo_value(a, k), y = engine::thermo_value(b, k);
    if (!(std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y)))) return false;
  }
  return a.step == b.step;
}

TEST(ThermoWriter, RowsReadBackAsTheWriterReturnedThem) {
  testing_support::ScratchDir scratch("densa_thermo_writer_");
  const auto file = scratch.path / "thermo.csv";
  std::vector<engine::ThermoSample> written;
  {
    io::ThermoWriter w = io::ThermoWriter::create(file);
    for (std::int64_t step : {0, 500, 1000}) written.push_back(w.write(sample(step)));
  }
  EXPECT_EQ(testing_support::slurp(file).rfind("step,strain,time,eta_r,", 0), 0u);
  EXPECT_EQ(written[1].eta_r, 0.3333333333);  // as the file holds it
  EXPECT_EQ(written[1].max_overlap, 1e-310);
  const auto rows = io::read_thermo(file);
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_TRUE(same_bits(rows[k], written[k])) << k;
}

TEST(ThermoWriter, AResumeKeepsTheRowsUpToTheCheckpointStep) {
  testing_support::ScratchDir scratch("densa_thermo_writer_");
  const auto file = scratch.path / "thermo.csv";
  {
    io::ThermoWriter w = io::ThermoWriter::create(file);
    for (std::int64_t step : {0, 500, 1000, 1500}) w.write(sample(step));
  }
  {
    io::ThermoWriter w = io::ThermoWriter::resume(file, 1000);
    w.write(sample(1500));
  }
  const auto rows = io::read_thermo(file);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[2].step, 1000);
  EXPECT_EQ(rows[3].step, 1500);
}

}  // namespace
}  // namespace densa
