// A thermo.csv written before a column existed (the header without eta_r_repulsion): it is read,
// and resumed, with that column as no data (NaN) in its rows; a header with a name that is not a
// column is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/errors.hpp"
#include "io/thermo_writer.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

// The header and one row of the columns without `left_out`, the value of column k being k + 1.
void write_without(const std::filesystem::path& file, const std::string& left_out,
                   std::int64_t step) {
  std::string head = "step", row = std::to_string(step);
  int k = 0;
  for (const auto& c : engine::thermo_columns()) {
    if (c == left_out) continue;
    head += ',';
    head += c;
    row += ',';
    row += std::to_string(++k);
  }
  std::ofstream(file) << head << "\n" << row << "\n";
}

TEST(ThermoOldHeader, AMissingColumnReadsAsNaNAndTheOthersByName) {
  testing_support::ScratchDir dir("densa_thermo_old_");
  const auto file = dir.path / "thermo.csv";
  write_without(file, "eta_r_repulsion", 100);
  const auto rows = io::read_thermo(file);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].step, 100);
  EXPECT_TRUE(std::isnan(rows[0].eta_r_repulsion));
  EXPECT_EQ(rows[0].strain, 1.0);
  EXPECT_EQ(rows[0].eta_r_hydro, 5.0);
  EXPECT_EQ(rows[0].sigma_xy, 6.0);  // the column after the missing one
}

TEST(ThermoOldHeader, AResumeRewritesTheRowsWithTheCurrentHeader) {
  testing_support::ScratchDir dir("densa_thermo_old_");
  const auto file = dir.path / "thermo.csv";
  write_without(file, "eta_r_repulsion", 100);
  { auto w = io::ThermoWriter::resume(file, 100); }
  const std::string text = testing_support::read_file(file);
  EXPECT_NE(text.find("eta_r_hydro,eta_r_repulsion,sigma_xy"), std::string::npos) << text;
  const auto rows = io::read_thermo(file);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(std::isnan(rows[0].eta_r_repulsion));
  EXPECT_EQ(rows[0].sigma_xy, 6.0);
}

TEST(ThermoOldHeader, AnUnknownOrRepeatedColumnIsRefused) {
  testing_support::ScratchDir dir("densa_thermo_old_");
  const auto file = dir.path / "thermo.csv";
  for (const char* head : {"step,strain,time,eta_r,bogus", "step,strain,strain,time",
                           "strain,step,time", "step,time,strain"}) {
    std::ofstream(file) << head << "\n";
    EXPECT_THROW(io::read_thermo(file), InputError) << head;
  }
}

}  // namespace
}  // namespace densa
