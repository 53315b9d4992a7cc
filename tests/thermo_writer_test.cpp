// thermo.csv writes an undefined value as NaN, which pandas reads as missing, and reads it back
// as NaN on resume (io/thermo_writer.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/thermo_writer.hpp"
#include "tests/cli_helpers.hpp"
#include "tests/scratch_dir.hpp"

namespace densa {
namespace {

TEST(ThermoWriter, UndefinedValuesAreWrittenAsNaNAndReadBack) {
  testing_support::ScratchDir dir("densa_thermo_writer_");
  const auto file = dir.path / "thermo.csv";
  engine::ThermoSample s;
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

}  // namespace
}  // namespace densa
