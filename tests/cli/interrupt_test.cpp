// A run survives being stopped (README "Stopping and resuming"): SIGTERM or SIGINT end it with
// a checkpoint, the rows so far and a summary saying "interrupted", exit code 4; a run killed
// outright resumes from its last wall-clock checkpoint; a damaged newest checkpoint gives way
// to the one before it. In each case `densa resume` then ends with the thermo rows of a run
// that was never stopped, bit for bit.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::line_count;
using testing_support::read_file;
using testing_support::run_densa;

// 200 spheres, a thermo row every 500 steps; the reference run goes to strain 0.1 (50000
// steps), a run to be stopped is given strain 10 so that it is still running when stopped.
constexpr const char* kConfig =
    "[system]\nn = 200\nphi = 0.5\n[active]\nfraction = 0.3\nforce = 1.0\npersistence = 0.5\n"
    "[shear]\nstrain = 0.1\n[output]\nthermo_every = 0.001\ncheckpoint_every = 0\n"
    "checkpoint_minutes = 0\n";

class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<testing_support::ScratchDir>("densa_interrupt_");
    dir_ = scratch_->path;
    cfg_ = dir_ / "c.toml";
    std::ofstream(cfg_) << kConfig;
  }
  // A long run a failed assertion left running is stopped with the test.
  void TearDown() override {
    if (child_ > 0) {
      ::kill(child_, SIGKILL);
      ::waitpid(child_, nullptr, 0);
    }
  }
  // The reference: a run to strain 0.1 that nothing stops, long against the moment a stopped run is
  // stopped on a fast node (a few thousand steps).
  std::string straight_thermo() {
    const auto r = run_densa("run " + cfg_.string() + " --out " + (dir_ / "straight").string() +
                             " --threads 1");
    EXPECT_EQ(r.code, 0) << r.output;
    return read_file(dir_ / "straight" / "thermo.csv");
  }
  // Starts a long run into `out` with the extra --set overrides.
  pid_t start_long_run(const fs::path& out, std::vector<std::string> sets = {}) {
    std::vector<std::string> args{"run",       cfg_.string(), "--out", out.string(),
                                  "--threads", "1",           "--set", "shear.strain=10"};
    for (auto& s : sets) {
      args.push_back("--set");
      args.push_back(s);
    }
    child_ = testing_support::spawn_densa(args, dir_ / (out.filename().string() + ".txt"));
    return child_;
  }
  // Waits for the long run: its exit code (128 + the signal that ended it).
  int wait_child() {
    const int code = testing_support::wait_for(child_);
    child_ = -1;
    return code;
  }
  std::unique_ptr<testing_support::ScratchDir> scratch_;
  fs::path dir_, cfg_;
  pid_t child_ = -1;
};

TEST_F(Interrupt, SigtermWritesACheckpointAndASummaryAndExitsWith4ThenResumeMatchesAStraightRun) {
  const std::string straight = straight_thermo();
  const fs::path out = dir_ / "stopped";
  const pid_t pid = start_long_run(out);
  ASSERT_TRUE(testing_support::wait_until(
      [&] { return line_count(out / "thermo.csv") >= 3 || testing_support::has_ended(pid); }));
  ::kill(pid, SIGTERM);
  ASSERT_EQ(wait_child(), 4) << read_file(dir_ / "stopped.txt");
  const std::string said = read_file(dir_ / "stopped.txt");
  EXPECT_NE(said.find("interrupted by SIGTERM"), std::string::npos) << said;
  EXPECT_NE(read_file(out / "log.txt").find("interrupted by SIGTERM"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(out / "densa.lock"));
  const auto summary = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(summary.at("status"), "interrupted");
  const auto steps_before = summary.at("timings").at("steps").get<std::int64_t>();
  EXPECT_GT(steps_before, 0);
  EXPECT_LT(steps_before, 50000);  // stopped well before the reference's end
  // The rows so far are the straight run's first rows.
  const std::string rows = read_file(out / "thermo.csv");
  EXPECT_EQ(straight.compare(0, rows.size(), rows), 0);

  const auto resumed = run_densa("resume " + out.string() + " --strain 0.1 --threads 1");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_EQ(read_file(out / "thermo.csv"), straight);
  const auto done = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(done.at("status"), "completed");
  EXPECT_EQ(done.at("timings").at("processes"), 2);
  EXPECT_EQ(done.at("timings").at("steps"), 50000);  // the two processes' steps
}

TEST_F(Interrupt, SigintStopsTheRunTheSameWay) {
  const fs::path out = dir_ / "stopped";
  const pid_t pid = start_long_run(out);
  ASSERT_TRUE(testing_support::wait_until(
      [&] { return line_count(out / "thermo.csv") >= 2 || testing_support::has_ended(pid); }));
  ::kill(pid, SIGINT);
  ASSERT_EQ(wait_child(), 4) << read_file(dir_ / "stopped.txt");
  EXPECT_NE(read_file(dir_ / "stopped.txt").find("interrupted by SIGINT"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(read_file(out / "summary.json")).at("status"), "interrupted");
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
}

// SIGKILL gives no chance to write anything: the wall-clock checkpoints (every 0.001 minutes
// here, none by strain) are what the resume starts from.
TEST_F(Interrupt, AKilledRunResumesFromItsLastWallClockCheckpoint) {
  const std::string straight = straight_thermo();
  const fs::path out = dir_ / "killed";
  const pid_t pid = start_long_run(out, {"output.checkpoint_minutes=0.001"});
  ASSERT_TRUE(testing_support::wait_until([&] {
    return (fs::exists(out / "checkpoint.prev.bin") && line_count(out / "thermo.csv") >= 3) ||
           testing_support::has_ended(pid);
  }));
  ::kill(pid, SIGKILL);
  ASSERT_EQ(wait_child(), 128 + SIGKILL);
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  const auto resumed = run_densa("resume " + out.string() + " --strain 0.1 --threads 1");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("taking over the lock"), std::string::npos) << resumed.output;
  EXPECT_EQ(read_file(out / "thermo.csv"), straight);
}

// The newest checkpoint damaged (a disk error, a kill by another tool while it was copied):
// the resume says so and starts from the one before.
TEST_F(Interrupt, ADamagedNewestCheckpointGivesWayToThePreviousOne) {
  const std::string straight = straight_thermo();
  const fs::path out = dir_ / "damaged";
  ASSERT_EQ(run_densa("run " + cfg_.string() + " --out " + out.string() +
                      " --threads 1 --set shear.strain=0.01 --set output.checkpoint_every=0.004")
                .code,
            0);
  ASSERT_TRUE(fs::exists(out / "checkpoint.prev.bin"));  // strain 0.008; the newest at 0.01
  {
    std::fstream f(out / "checkpoint.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(out / "checkpoint.bin") / 2));
    f.put('\x5a');
  }
  const auto resumed = run_densa("resume " + out.string() + " --strain 0.1 --threads 1");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("checksum mismatch"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming from the checkpoint before it"), std::string::npos)
      << resumed.output;
  EXPECT_NE(resumed.output.find("checkpoint.prev.bin"), std::string::npos) << resumed.output;
  EXPECT_EQ(read_file(out / "thermo.csv"), straight);
  // Neither readable: both named.
  for (const char* f : {"checkpoint.bin", "checkpoint.prev.bin"}) std::ofstream(out / f) << "x";
  const auto neither = run_densa("resume " + out.string());
  EXPECT_EQ(neither.code, 2) << neither.output;
  EXPECT_NE(neither.output.find("checkpoint.prev.bin"), std::string::npos) << neither.output;
}

}  // namespace
}  // namespace densa
