// A run directory belongs to one run (README "Run directories"): `densa run` refuses one that
// holds a run unless --overwrite, which removes the old run's outputs (and nothing else); a
// directory being written is locked (DIR/densa.lock) against a second writer, and a lock left by
// a dead process is taken over with a warning; a directory given as the config is refused.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/errors.hpp"
#include "io/run_lock.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::read_file;
using testing_support::run_densa;

// 200 spheres to strain 0.004 in 2000 steps, a .vtu frame every 0.002.
fs::path small_config(const fs::path& dir, const std::string& extra = "") {
  const fs::path f = dir / "small.toml";
  std::ofstream(f) << "[system]\nn = 200\nphi = 0.5\n[shear]\nstrain = 0.004\n[output]\n"
                      "thermo_every = 0.001\ncheckpoint_every = 0.002\nvtk_every = 0.002\n"
                   << extra;
  return f;
}

std::string run_in(const fs::path& cfg, const fs::path& out, const std::string& more = "") {
  return "run " + cfg.string() + " --out " + out.string() + " --threads 1 " + more;
}

TEST(RunDirectory, AnExistingRunIsRefusedUnlessOverwriteWhichRemovesItsOutputsOnly) {
  testing_support::ScratchDir scratch("densa_rundir_");
  const fs::path cfg = small_config(scratch.path);
  const fs::path out = scratch.path / "out";
  ASSERT_EQ(run_densa(run_in(cfg, out)).code, 0);
  ASSERT_TRUE(fs::exists(out / "particles_000002.vtu"));
  fs::create_directories(out / "render");
  std::ofstream(out / "render" / "chains_000000.png") << "an old picture";
  std::ofstream(out / "notes.txt") << "the user's own file";
  const std::string thermo = read_file(out / "thermo.csv");

  const auto again = run_densa(run_in(cfg, out));
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("already holds a run"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("densa resume " + out.string()), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("--overwrite"), std::string::npos) << again.output;
  EXPECT_EQ(read_file(out / "thermo.csv"), thermo);  // nothing touched
  EXPECT_FALSE(fs::exists(out / "densa.lock"));

  // --overwrite with no frames: none of the old run's frames or pictures survive it.
  const auto over = run_densa(run_in(cfg, out, "--overwrite --set output.vtk_every=0"));
  ASSERT_EQ(over.code, 0) << over.output;
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(e.path().extension() == ".vtu" || e.path().extension() == ".pvd" ||
                 e.path().extension() == ".png")
        << name;
  }
  EXPECT_FALSE(fs::exists(out / "render"));
  EXPECT_EQ(read_file(out / "notes.txt"), "the user's own file");
  EXPECT_TRUE(fs::exists(out / "thermo.csv"));
  EXPECT_FALSE(fs::exists(out / "densa.lock"));
}

TEST(RunDirectory, ADirectoryHoldingOnlyItsConfigIsNotARun) {
  testing_support::ScratchDir scratch("densa_rundir_");
  const fs::path out = scratch.path / "out";
  fs::create_directories(out);
  const fs::path cfg = out / "config.toml";
  std::ofstream(cfg) << read_file(small_config(scratch.path));
  const auto r = run_densa(run_in(cfg, out, "--set output.vtk_every=0"));
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(RunDirectory, ASecondWriterIsRefusedNamingTheHolder) {
  testing_support::ScratchDir scratch("densa_rundir_");
  const fs::path cfg = small_config(scratch.path);
  const fs::path out = scratch.path / "out";
  fs::create_directories(out);
  std::ostringstream warnings;
  {
    const io::RunLock held = io::RunLock::acquire(out, warnings);
    const auto holder = nlohmann::json::parse(read_file(out / "densa.lock"));
    EXPECT_EQ(holder.at("pid").get<long long>(), static_cast<long long>(::getpid()));
    EXPECT_EQ(holder.at("host").get<std::string>(), io::host_name());
    EXPECT_TRUE(holder.at("started").is_string());
    const std::string pid = "pid " + std::to_string(::getpid());
    const auto run = run_densa(run_in(cfg, out));
    EXPECT_EQ(run.code, 2) << run.output;
    EXPECT_NE(run.output.find(pid), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("densa.lock"), std::string::npos) << run.output;
    EXPECT_FALSE(fs::exists(out / "thermo.csv"));
    const auto resume = run_densa("resume " + out.string());
    EXPECT_EQ(resume.code, 2) << resume.output;
    EXPECT_NE(resume.output.find(pid), std::string::npos) << resume.output;
    // In this process too: a second lock on the directory is refused.
    EXPECT_THROW(io::RunLock::acquire(out, warnings), InputError);
  }
  EXPECT_FALSE(fs::exists(out / "densa.lock"));
  EXPECT_TRUE(warnings.str().empty()) << warnings.str();
  EXPECT_EQ(run_densa(run_in(cfg, out)).code, 0);
}

TEST(RunDirectory, ALockLeftByADeadProcessIsTakenOverWithAWarning) {
  testing_support::ScratchDir scratch("densa_rundir_");
  const fs::path cfg = small_config(scratch.path);
  const fs::path out = scratch.path / "out";
  fs::create_directories(out);
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ASSERT_EQ(testing_support::wait_for(dead), 0);
  std::ofstream(out / "densa.lock")
      << nlohmann::json{{"pid", dead}, {"host", io::host_name()}, {"started", "then"}}.dump();
  const auto r = run_densa(run_in(cfg, out));
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string warning = "taking over the lock";
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pid " + std::to_string(dead)), std::string::npos) << r.output;
  EXPECT_NE(read_file(out / "log.txt").find(warning), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "densa.lock"));
}

// Two `densa run` into one directory at once: one runs, the other is refused (by the lock, or,
// if the first has finished, as a directory holding a run), and the run is whole.
TEST(RunDirectory, TwoRunsStartedTogetherIntoOneDirectoryGiveOneRun) {
  testing_support::ScratchDir scratch("densa_rundir_");
  const fs::path cfg = small_config(scratch.path);
  const fs::path out = scratch.path / "out";
  const std::vector<std::string> args{"run", cfg.string(), "--out", out.string(), "--threads", "1"};
  const pid_t a = testing_support::spawn_densa(args, scratch.path / "a.txt");
  const pid_t b = testing_support::spawn_densa(args, scratch.path / "b.txt");
  const int code_a = testing_support::wait_for(a), code_b = testing_support::wait_for(b);
  const std::string said = read_file(scratch.path / "a.txt") + read_file(scratch.path / "b.txt");
  EXPECT_EQ(std::min(code_a, code_b), 0) << said;
  EXPECT_EQ(std::max(code_a, code_b), 2) << said;
  EXPECT_EQ(testing_support::line_count(out / "thermo.csv"), 6);  // header + strains 0..0.004
  const auto summary = nlohmann::json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(summary.at("status"), "completed");
  EXPECT_EQ(summary.at("timings").at("steps"), 2000);
}

TEST(RunDirectory, ADirectoryGivenAsTheConfigIsRefused) {
  testing_support::ScratchDir scratch("densa_rundir_");
  const fs::path out = scratch.path / "out";
  const auto r = run_densa("run " + scratch.path.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("'" + scratch.path.string() + "' is a directory"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace densa
