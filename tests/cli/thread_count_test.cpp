// The OpenMP team's size from the command line (app/thread_count.hpp): a negative count is
// refused by run, resume and bench like a negative run.threads, and a team larger than the CPUs
// the process may use starts with a warning.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "app/thread_count.hpp"
#include "engine/errors.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::read_file;
using testing_support::run_densa;
using testing_support::ScratchDir;

// 100 spheres to strain 0.002 (1000 steps, well under a second), a checkpoint at the end.
fs::path tiny_config(const fs::path& dir) {
  const fs::path f = dir / "tiny.toml";
  std::ofstream(f) << "[system]\nn = 100\nphi = 0.45\n[shear]\nstrain = 0.002\n"
                      "[output]\nthermo_every = 0.001\n";
  return f;
}

TEST(ThreadCount, NegativeCountsAreRefusedWithCode2NamingTheOption) {
  const ScratchDir dir("threads_");
  const auto cfg = tiny_config(dir.path).string();
  const auto out = dir.path / "out";
  for (const std::string args : {"--threads -1", "--set run.threads=-1"}) {
    const auto r = run_densa("run " + cfg + " --out " + out.string() + " " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    const std::string named = args.starts_with("--set") ? "run.threads" : "--threads";
    EXPECT_NE(r.output.find(named + " must be >= 0"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }

  // resume: refused before anything of the run is touched.
  const auto run = dir.path / "run";
  ASSERT_EQ(run_densa("run " + cfg + " --out " + run.string()).code, 0);
  const std::string summary = read_file(run / "summary.json");
  const auto r = run_densa("resume " + run.string() + " --strain 0.004 --threads -1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--threads must be >= 0"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(run / "summary.json"), summary);

  // bench: each count of the list is a team size, at least 1.
  for (const std::string list : {"-1", "0", "1 -2"}) {
    const auto b = run_densa("bench contact --steps 2 --warmup 0 --threads " + list);
    EXPECT_EQ(b.code, 2) << list << ": " << b.output;
    EXPECT_NE(b.output.find("--threads must be >= 1"), std::string::npos) << b.output;
    EXPECT_EQ(b.output.find("part-steps/s"), std::string::npos) << "timed anyway: " << b.output;
  }
}

TEST(ThreadCount, OversubscriptionWarningNamesTheThreadsAndTheCpus) {
  EXPECT_EQ(app::oversubscription_warning(2, 2), "");
  EXPECT_EQ(app::oversubscription_warning(1, 8), "");
  const std::string w = app::oversubscription_warning(1000, 2);
  EXPECT_NE(w.find("1000 threads on 2 CPUs"), std::string::npos) << w;
  EXPECT_NE(w.find("slower"), std::string::npos) << w;
  EXPECT_NE(app::oversubscription_warning(2, 1).find("2 threads on 1 CPU:"), std::string::npos);
  EXPECT_NO_THROW(app::check_thread_count(0, 0, "run.threads"));
  EXPECT_THROW(app::check_thread_count(-1, 0, "run.threads"), InputError);
  EXPECT_THROW(app::check_thread_count(0, 1, "--threads"), InputError);
  EXPECT_THROW(app::check_thread_count(std::int64_t{1} << 40, 0, "run.threads"), InputError);
}

// Pinned to one CPU (omp_get_num_procs counts the affinity mask), two threads are one too
// many for run, resume and bench; one thread is not.
TEST(ThreadCount, MoreThreadsThanCpusStartWithAWarning) {
  const ScratchDir dir("threads_");
  const auto cfg = tiny_config(dir.path).string();
  const auto run = dir.path / "run";
  const std::string warning = "warning: 2 threads on 1 CPU";
  auto densa_on_one_cpu = [](const std::string& args) {
    return testing_support::run_densa_under("taskset -c 0", args);
  };
  auto r = densa_on_one_cpu("run " + cfg + " --out " + run.string() + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
  r = densa_on_one_cpu("resume " + run.string() + " --strain 0.003 --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning:"), std::string::npos) << r.output;
  r = densa_on_one_cpu("resume " + run.string() + " --strain 0.004 --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
  r = densa_on_one_cpu("bench contact --set system.n=100 --steps 2 --warmup 0 --threads 1 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
}

}  // namespace
}  // namespace densa
