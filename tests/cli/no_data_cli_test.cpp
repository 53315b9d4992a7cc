// No data reads as no data from the command line: NaN in thermo.csv, null in summary.json, "n/a"
// on the console, with a warning saying why; an analysis that has nothing to work on is refused.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::read_file;
using testing_support::run_densa;

const char* kSmall = "[system]\nn = 200\nphi = 0.5\n";

fs::path write_config(const fs::path& dir, const std::string& text) {
  const fs::path f = dir / "c.toml";
  std::ofstream(f) << text;
  return f;
}

// The values of column `name` of a CSV file, as text.
std::vector<std::string> column(const fs::path& csv, const std::string& name) {
  std::ifstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::stringstream header(line);
  int at = -1;
  for (int k = 0; std::getline(header, cell, ','); ++k)
    if (cell == name) at = k;
  std::vector<std::string> values;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    for (int k = 0; std::getline(row, cell, ','); ++k)
      if (k == at) values.push_back(cell);
  }
  return values;
}

TEST(NoDataCli, AnEmptySteadyWindowIsNullNotZero) {
  testing_support::ScratchDir dir("densa_nodata_");
  const auto cfg = write_config(dir.path, std::string(kSmall) +
                                              "[shear]\nstrain = 0.01\n[output]\nthermo_every = "
                                              "0.002\n[analysis]\nsteady_start = 1.5\n");
  const auto out = dir.path / "run";
  const auto r = run_densa("run " + cfg.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(j["status"], "completed");
  for (const char* q : {"eta_r", "eta_r_contact", "pressure", "mu", "z", "theta_s"}) {
    EXPECT_TRUE(j["steady"][q]["mean"].is_null()) << q;
    EXPECT_TRUE(j["steady"][q]["err"].is_null()) << q;
    EXPECT_TRUE(j["steady"][q]["window"].is_null()) << q;
  }
  EXPECT_TRUE(j["velocity_correlation"]["xi"].is_null());
  EXPECT_TRUE(j["velocity_correlation"]["file"].is_null());
  EXPECT_FALSE(fs::exists(out / "velocity_correlation.csv"));
  EXPECT_NE(r.output.find("Warning: no thermo row in the steady window (strain >= 1.5"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("+- 0\n"), std::string::npos) << r.output;
}

TEST(NoDataCli, ARunToStrainZeroHasValuesButNoErrorBars) {
  testing_support::ScratchDir dir("densa_nodata_");
  const auto cfg = write_config(dir.path, std::string(kSmall) + "[shear]\nstrain = 0\n");
  const auto out = dir.path / "run";
  const auto r = run_densa("run " + cfg.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_TRUE(j["steady"]["eta_r"]["mean"].is_number());
  EXPECT_TRUE(j["steady"]["eta_r"]["err"].is_null());
  EXPECT_NE(r.output.find("+- n/a"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fewer than analysis.blocks = 8: no error bars"), std::string::npos)
      << r.output;
}

TEST(NoDataCli, OneBlockIsRefused) {
  testing_support::ScratchDir dir("densa_nodata_");
  const auto cfg = write_config(dir.path, std::string(kSmall) + "[shear]\nstrain = 0.01\n");
  const auto out = dir.path / "run";
  const auto r =
      run_densa("run " + cfg.string() + " --out " + out.string() + " --set analysis.blocks=1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("analysis.blocks must be >= 2"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(NoDataCli, ViscositiesWithoutShearAreNaNInThermoAndNullInTheSummary) {
  testing_support::ScratchDir dir("densa_nodata_");
  // shear.rate = 0: strains are times; active swimmers keep the suspension moving.
  const auto cfg =
      write_config(dir.path, std::string(kSmall) +
                                 "[shear]\nrate = 0\nstrain = 0.2\n[output]\nthermo_every = 0.02\n"
                                 "[active]\nfraction = 0.5\nforce = 0.01\n");
  const auto out = dir.path / "run";
  const auto r = run_densa("run " + cfg.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto eta = column(out / "thermo.csv", "eta_r");
  ASSERT_EQ(eta.size(), 11u);
  for (const auto& v : eta) EXPECT_EQ(v, "NaN");
  const auto j = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_TRUE(j["steady"]["eta_r"]["mean"].is_null());
  EXPECT_EQ(j["steady"]["eta_r"]["undefined"].get<int>(), 6);  // the window: times 0.1 ... 0.2
  EXPECT_TRUE(j["steady"]["pressure"]["mean"].is_number());
  EXPECT_NE(r.output.find("eta_r          = n/a"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("       n/a"), std::string::npos) << r.output;  // the thermo lines
}

}  // namespace
}  // namespace densa
