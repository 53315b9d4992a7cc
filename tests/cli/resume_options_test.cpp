// `densa resume DIR [--strain S]` as the README states it: a strain below the one reached is
// refused, the timings of the earlier processes are kept and added to, the run's config.toml
// says the new strain, and c(r) is that of a run straight to S (the steady window's samples
// only, though the shorter run's window started earlier).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/config.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::read_file;
using testing_support::run_densa;

// 200 spheres, 500 steps per 0.001 of strain; c(r) every 0.001 in the steady window (its second
// half: [0.002, 0.004] for a run to 0.004, [0.004, 0.008] for a run to 0.008).
fs::path config(const fs::path& dir) {
  const fs::path f = dir / "c.toml";
  std::ofstream(f) << "[system]\nn = 200\nphi = 0.5\n[shear]\nstrain = 0.004\n[output]\n"
                      "thermo_every = 0.001\ncheckpoint_every = 0.002\n[analysis]\n"
                      "correlation_every = 0.001\n";
  return f;
}

nlohmann::json summary(const fs::path& out) {
  return nlohmann::json::parse(read_file(out / "summary.json"));
}

TEST(ResumeOptions, AStrainBelowTheOneReachedIsRefusedAndNothingIsWritten) {
  testing_support::ScratchDir scratch("densa_resume_options_");
  const fs::path out = scratch.path / "out";
  ASSERT_EQ(
      run_densa("run " + config(scratch.path).string() + " --out " + out.string() + " --threads 1")
          .code,
      0);
  const std::string before = read_file(out / "summary.json");
  const std::string thermo = read_file(out / "thermo.csv");
  const std::string log = read_file(out / "log.txt");
  const auto r = run_densa("resume " + out.string() + " --strain 0.002");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--strain 0.002"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("already reached strain 0.004"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(out / "summary.json"), before);
  EXPECT_EQ(read_file(out / "thermo.csv"), thermo);
  EXPECT_EQ(read_file(out / "log.txt"), log);
  EXPECT_EQ(run_densa("resume " + out.string() + " --strain -1").code, 2);
}

TEST(ResumeOptions, ResumingAFinishedRunKeepsItsTimings) {
  testing_support::ScratchDir scratch("densa_resume_options_");
  const fs::path out = scratch.path / "out";
  ASSERT_EQ(
      run_densa("run " + config(scratch.path).string() + " --out " + out.string() + " --threads 1")
          .code,
      0);
  const auto first = summary(out).at("timings");
  ASSERT_EQ(first.at("steps"), 2000);
  ASSERT_EQ(first.at("processes"), 1);
  const auto r = run_densa("resume " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("0 steps to strain 0.004"), std::string::npos) << r.output;
  const auto again = summary(out).at("timings");
  EXPECT_EQ(again.at("steps"), 2000);
  EXPECT_EQ(again.at("processes"), 2);
  EXPECT_GE(again.at("loop_seconds").get<double>(), first.at("loop_seconds").get<double>());
  EXPECT_GE(again.at("kernels").at("pair").get<double>(),
            first.at("kernels").at("pair").get<double>());
  EXPECT_GT(again.at("kernels").at("pair").get<double>(), 0.0);
  EXPECT_EQ(summary(out).at("status"), "completed");
}

TEST(ResumeOptions, ALongerRunByResumeHasTheConfigAndTheCorrelationOfAStraightRun) {
  testing_support::ScratchDir scratch("densa_resume_options_");
  const fs::path cfg = config(scratch.path);
  const fs::path straight = scratch.path / "straight", split = scratch.path / "split";
  ASSERT_EQ(run_densa("run " + cfg.string() + " --out " + straight.string() +
                      " --threads 1 --set shear.strain=0.008")
                .code,
            0);
  ASSERT_EQ(run_densa("run " + cfg.string() + " --out " + split.string() + " --threads 1").code, 0);
  EXPECT_EQ(summary(split).at("velocity_correlation").at("samples"), 3);  // 0.002, 0.003, 0.004
  const auto r = run_densa("resume " + split.string() + " --strain 0.008 --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  // The config as run: the straight run's, but for the directory.
  auto as_run = io::load_config((split / "config.toml").string(), {});
  EXPECT_EQ(as_run.shear.strain, 0.008);
  as_run.output.dir = straight.string();
  EXPECT_EQ(io::config_to_toml(as_run), read_file(straight / "config.toml"));
  EXPECT_EQ(read_file(split / "thermo.csv"), read_file(straight / "thermo.csv"));
  const auto a = summary(straight).at("velocity_correlation");
  const auto b = summary(split).at("velocity_correlation");
  EXPECT_EQ(a.at("samples"), 5);  // 0.004, ..., 0.008
  EXPECT_EQ(b.at("samples"), a.at("samples"));
  EXPECT_EQ(b.at("xi"), a.at("xi"));
  EXPECT_EQ(read_file(split / "velocity_correlation.csv"),
            read_file(straight / "velocity_correlation.csv"));
  // And the steady-state statistics, bit for bit.
  EXPECT_EQ(summary(split).at("steady"), summary(straight).at("steady"));
}

TEST(ResumeOptions, ADirectoryWithoutACheckpointIsRefusedSayingHowToStartAgain) {
  testing_support::ScratchDir scratch("densa_resume_options_");
  std::ofstream(scratch.path / "thermo.csv") << "step,strain\n";  // a run killed at once
  const auto r = run_densa("resume " + scratch.path.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("holds no checkpoint"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--overwrite"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(scratch.path / "densa.lock"));
  EXPECT_FALSE(fs::exists(scratch.path / "log.txt"));
}

}  // namespace
}  // namespace densa
