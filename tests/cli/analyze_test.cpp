// `densa analyze` recomputes c(r) from the particle frames: with frames at the run's own
// sampling strains it must reproduce the run's velocity_correlation.csv exactly.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/cli_helpers.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;

int densa(const std::string& args) { return testing_support::run_densa(args).code; }
using testing_support::read_file;

TEST(Analyze, ReproducesTheRunsVelocityCorrelationFromItsFrames) {
  const fs::path dir = fs::path(::testing::TempDir()) / "densa_analyze";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "c.toml") << "[system]\nn = 200\nphi = 0.5\n[shear]\nstrain = 0.004\n"
                                   "[output]\nthermo_every = 0.001\nvtk_every = 0.001\n"
                                   "[analysis]\nsteady_start = 0.002\ncorrelation_every = 0.001\n";
  ASSERT_EQ(densa("run " + (dir / "c.toml").string() + " --out " + (dir / "run").string()), 0);
  ASSERT_EQ(densa("analyze " + (dir / "run").string() + " --from 0.002 --out " +
                  (dir / "again.csv").string()),
            0);
  const std::string original = read_file(dir / "run" / "velocity_correlation.csv");
  ASSERT_FALSE(original.empty());
  EXPECT_EQ(original, read_file(dir / "again.csv"));
  EXPECT_EQ(densa("analyze " + (dir / "nothing").string()), 2);
  // A fit start beyond every pair (c(r) reaches L/2): refused, nothing written.
  const auto far = testing_support::run_densa("analyze " + (dir / "run").string() +
                                              " --rmin 100 --out " + (dir / "far.csv").string());
  EXPECT_EQ(far.code, 2) << far.output;
  EXPECT_NE(far.output.find("--rmin 100"), std::string::npos) << far.output;
  EXPECT_FALSE(fs::exists(dir / "far.csv"));
}

}  // namespace
}  // namespace densa
