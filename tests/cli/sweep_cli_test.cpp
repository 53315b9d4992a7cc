// `densa sweep` and `densa collect` from the command line: a small local sweep, its table, a
// rerun that does nothing, bad input (exit 2, nothing created) and the SLURM submission's
// failures (no sbatch, a failing sbatch: nothing marked submitted).
#include <gtest/gtest.h>
#include <algorithm>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/sweep_test_support.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::parse_csv;
using testing_support::read_file;
using testing_support::run_densa;
using testing_support::ScratchDir;
using testing_support::write_text;

const std::string kSweep =
    "[sweep]\nbase = \"base.toml\"\nreplicas = 2\n[sweep.grid]\n\"system.phi\" = [0.5, 0.52]\n";

struct SmallSweep {
  ScratchDir d{"sweep_cli_"};
  fs::path file = d.path / "sweep.toml";
  fs::path out = d.path / "out";
  explicit SmallSweep(const std::string& sweep = kSweep, double strain = 0.1) {
    write_text(d.path / "base.toml", testing_support::small_base(strain));
    write_text(file, sweep);
  }
  std::string args(const std::string& more = "") const {
    return "sweep " + file.string() + " --out " + out.string() + " " + more;
  }
};

TEST(SweepCli, SmallLocalSweepRunsEveryRunAndCollectGivesOneRowEach) {
  SmallSweep s;
  const auto r = run_densa(s.args("--jobs 2"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto manifest = nlohmann::json::parse(read_file(s.out / "sweep.json"));
  ASSERT_EQ(manifest["runs"].size(), 4u);
  for (const char* run : {"phi0.5_s1", "phi0.5_s2", "phi0.52_s1", "phi0.52_s2"}) {
    EXPECT_TRUE(fs::exists(s.out / run / "config.toml")) << run;
    EXPECT_TRUE(fs::exists(s.out / run / "densa.log")) << run;
    const auto summary = nlohmann::json::parse(read_file(s.out / run / "summary.json"));
    EXPECT_EQ(summary["status"], "completed") << run;
    EXPECT_EQ(summary["config"]["system"]["seed"], run[std::string(run).size() - 1] - '0');
  }
  const auto c = run_densa("collect " + s.out.string());
  ASSERT_EQ(c.code, 0) << c.output;
  const auto t = parse_csv(c.output);
  ASSERT_EQ(t.rows.size(), 4u);
  EXPECT_EQ(t.header[0], "dir");
  EXPECT_EQ(t.header[1], "system.phi");
  EXPECT_EQ(t.at(2, "dir"), "phi0.52_s1");
  EXPECT_EQ(t.at(2, "system.phi"), "0.52");
  EXPECT_EQ(t.at(2, "seed"), "1");
  const auto summary = nlohmann::json::parse(read_file(s.out / "phi0.52_s1" / "summary.json"));
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(t.at(k, "status"), "done");
    EXPECT_EQ(t.at(k, "exit_code"), "NaN");
    EXPECT_DOUBLE_EQ(std::stod(t.at(k, "strain")), 0.1);
  }
  // The table's numbers are summary.json's, exactly; null there (too few blocks for an error
  // bar) is NaN here.
  // <q>_plateau is summary.json's plateau where there is an error bar, NaN where there is none.
  for (const char* q : {"eta_r", "mu", "z", "theta_s"}) {
    const auto& v = summary["steady"][q];
    const std::string cell = t.at(2, std::string(q) + "_plateau");
    if (v["err"].is_null())
      EXPECT_EQ(cell, "NaN") << q;
    else
      EXPECT_EQ(cell, v["plateau"].get<bool>() ? "true" : "false") << q;
  }
  EXPECT_EQ(std::count(t.header.begin(), t.header.end(), "xi_plateau"), 0);
  for (const char* q : {"eta_r", "mu", "z"})
    for (const char* part : {"mean", "err"}) {
      const auto& v = summary["steady"][q][part];
      const std::string cell = t.at(2, std::string(q) + "_" + part);
      if (v.is_null()) {
        EXPECT_EQ(cell, "NaN") << q << part;
      } else {
        EXPECT_EQ(std::stod(cell), v.get<double>()) << q << part;
      }
    }
  for (const char* q : {"eta_r_contact_mean", "pressure_mean", "J_mean", "z_mean", "n_fc_mean",
                        "theta_s_mean", "N1_mean", "N2_mean", "xi_mean", "xi_err"})
    EXPECT_NO_FATAL_FAILURE(t.col(q));
  // --out writes the same table to a file.
  ASSERT_EQ(run_densa("collect " + s.out.string() + " --out " + (s.d.path / "t.csv").string()).code,
            0);
  EXPECT_EQ(read_file(s.d.path / "t.csv"), c.output);
}

TEST(SweepCli, RerunningAFinishedSweepSkipsEveryRunAndChangesNothing) {
  SmallSweep s;
  ASSERT_EQ(run_densa(s.args("--jobs 2")).code, 0);
  const auto before = read_file(s.out / "phi0.5_s1" / "summary.json");
  const auto log = read_file(s.out / "phi0.5_s1" / "densa.log");
  const auto r = run_densa(s.args("--jobs 2"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("4 done, 0 to start"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nothing to run"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(s.out / "phi0.5_s1" / "summary.json"), before);
  EXPECT_EQ(read_file(s.out / "phi0.5_s1" / "densa.log"), log);
}

TEST(SweepCli, CollectByStateAveragesTheSeeds) {
  SmallSweep s;
  ASSERT_EQ(run_densa(s.args("--jobs 2")).code, 0);
  const auto runs = parse_csv(run_densa("collect " + s.out.string()).output);
  const auto c = run_densa("collect " + s.out.string() + " --by-state");
  ASSERT_EQ(c.code, 0) << c.output;
  const auto t = parse_csv(c.output);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.header[0], "system.phi");
  EXPECT_EQ(t.at(1, "system.phi"), "0.52");
  EXPECT_EQ(t.at(1, "runs"), "2");
  EXPECT_EQ(t.at(1, "seeds"), "2");
  // Two seeds: mean (x1 + x2) / 2 and standard error |x1 - x2| / 2.
  const double x1 = std::stod(runs.at(2, "eta_r_mean")), x2 = std::stod(runs.at(3, "eta_r_mean"));
  EXPECT_DOUBLE_EQ(std::stod(t.at(1, "eta_r_mean")), 0.5 * (x1 + x2));
  EXPECT_DOUBLE_EQ(std::stod(t.at(1, "eta_r_err")), 0.5 * std::abs(x1 - x2));
}

TEST(SweepCli, DryRunPrintsThePlanAndCreatesNothing) {
  SmallSweep s;
  const auto r = run_densa(s.args("--dry-run"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("phi0.52_s2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("4 to start"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(s.out));
}

TEST(SweepCli, SlurmDryRunPrintsTheJobArrayScript) {
  SmallSweep s(kSweep +
               "[sweep.slurm]\npartition = \"short\"\ntime = \"04:00:00\"\n"
               "extra = [\"--mem=2G\"]\n");
  const auto r = run_densa(s.args("--slurm --dry-run --threads 2 --account rheo --partition long"));
  EXPECT_EQ(r.code, 0) << r.output;
  for (const char* line :
       {"#SBATCH --array=0-3\n", "#SBATCH --cpus-per-task=2\n", "#SBATCH --signal=B:TERM@120\n",
        "#SBATCH --requeue\n", "#SBATCH --partition=long\n", "#SBATCH --time=04:00:00\n",
        "#SBATCH --account=rheo\n", "#SBATCH --mem=2G\n", "'phi0.52_s2'\n", "sweep-task",
        "--threads 2 --requeue"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << " not in:\n" << r.output;
  EXPECT_FALSE(fs::exists(s.out));
}

// Bad input: exit 2, a message naming it, and no sweep directory.
TEST(SweepCli, BadSweepsExitWith2AndCreateNothing) {
  const std::string head = "[sweep]\nbase = \"base.toml\"\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "[sweep.grid]\n\"system.bogus\" = [1]\n", "system.bogus"},
      {head + "[sweep.grid]\n\"system.n\" = [true]\n", "system.n"},
      {head + "[sweep.grid]\n\"system.phi\" = []\n", "empty grid"},
      {head + "[sweep.grid]\n\"system.phi\" = [0.5, 0.9]\n", "line 4: run 'phi0.9_s1'"},
      {head + "[sweep.grid]\n\"run.dt\" = [0.05]\n", "run.dt"},
      {"[sweep]\nbase = \"nope.toml\"\n", "nope.toml"},
      {head + "[[sweep.point]]\n\"active.force\" = 1\n[[sweep.point]]\n\"active.force\" = 1.0\n",
       "same directory 'fa1_s1'"},
  };
  for (const auto& [text, expect] : cases) {
    SmallSweep s(text);
    const auto r = run_densa(s.args());
    EXPECT_EQ(r.code, 2) << text << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << expect << " not in: " << r.output;
    EXPECT_NE(r.output.find("sweep.toml"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(s.out)) << text;
  }
  SmallSweep s;
  EXPECT_EQ(run_densa("sweep " + (s.d.path / "missing.toml").string()).code, 2);
  EXPECT_EQ(run_densa(s.args("--jobs 0")).code, 2);
  EXPECT_FALSE(fs::exists(s.out));
  EXPECT_EQ(run_densa("collect " + s.d.path.string()).code, 2);  // not a sweep directory
}

TEST(SweepCli, DirectoryHoldingAnotherSweepIsRefusedUnlessForced) {
  SmallSweep s;
  ASSERT_EQ(run_densa(s.args("--jobs 2")).code, 0);
  const auto manifest = read_file(s.out / "sweep.json");
  // Another strain: other configs in the same directories.
  write_text(s.d.path / "base.toml", testing_support::small_base(0.12));
  auto r = run_densa(s.args());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("holds a different sweep"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(s.out / "sweep.json"), manifest);
  // A directory with other files and no manifest.
  const fs::path other = s.d.path / "other";
  write_text(other / "notes.txt", "mine\n");
  r = run_densa("sweep " + s.file.string() + " --out " + other.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no sweep.json"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(other / "sweep.json"));
  // --force takes it over: the runs whose config changed start over (densa run --overwrite).
  if (!testing_support::densa_run_has_overwrite())
    GTEST_SKIP() << "this densa run has no --overwrite (the run-directory contract), which "
                    "starting a run over needs";
  r = run_densa(s.args("--force --jobs 2"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("4 to start over"), std::string::npos) << r.output;
  const auto t = parse_csv(run_densa("collect " + s.out.string()).output);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(std::stod(t.at(k, "strain")), 0.12);
}

// A PATH holding only `sbatch` (a script) and what densa runs for it.
fs::path fake_bin(const fs::path& dir, const std::string& sbatch_body) {
  const fs::path bin = dir / "bin";
  write_text(bin / "sbatch", "#!/bin/sh\n" + sbatch_body);
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  return bin;
}

TEST(SweepCli, SlurmWithoutSbatchOrWithAFailingOneSubmitsNothing) {
  SmallSweep s;
  testing_support::CliResult r;
  {
    const std::string cmd = "PATH=/nonexistent " + std::string(DENSA_BINARY) + " " +
                            s.args("--slurm") + " > " + (s.d.path / "o.txt").string() + " 2>&1";
    const int st = std::system(cmd.c_str());
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.output = read_file(s.d.path / "o.txt");
  }
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("'sbatch' is not on PATH"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(s.out));

  const fs::path bin =
      fake_bin(s.d.path, "echo 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n");
  auto with_path = [&](const std::string& args) {
    const std::string cmd = "PATH=" + bin.string() + ":/usr/bin:/bin " + std::string(DENSA_BINARY) +
                            " " + args + " > " + (s.d.path / "o.txt").string() + " 2>&1";
    const int st = std::system(cmd.c_str());
    return testing_support::CliResult{WIFEXITED(st) ? WEXITSTATUS(st) : -1,
                                      read_file(s.d.path / "o.txt")};
  };
  r = with_path(s.args("--slurm --partition nope"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("invalid partition specified: nope"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("nothing submitted"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(s.out));  // created for the submission, removed again
  // An existing sweep directory keeps what it had; nothing is recorded as submitted.
  ASSERT_EQ(run_densa(s.args("--dry-run")).code, 0);
  ASSERT_EQ(run_densa(s.args("--jobs 2")).code, 0);
  write_text(s.d.path / "base.toml", testing_support::small_base(0.1));
  const fs::path run = s.out / "phi0.5_s1";
  fs::remove(run / "summary.json");
  fs::remove(run / "checkpoint.bin");
  fs::remove(run / "thermo.csv");
  fs::remove(run / "exit.json");
  r = with_path(s.args("--slurm"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(fs::exists(s.out / "sweep.json"));
  EXPECT_FALSE(fs::exists(s.out / "slurm" / "submissions.json"));
  EXPECT_FALSE(fs::exists(s.out / "slurm" / "array_1.sh"));

  // A working sbatch: the job id is printed and recorded with the runs still to do (one).
  fake_bin(s.d.path, "echo 4242\n");
  r = with_path(s.args("--slurm"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Submitted job array 4242 (1 tasks"), std::string::npos) << r.output;
  const auto subs = nlohmann::json::parse(read_file(s.out / "slurm" / "submissions.json"));
  ASSERT_EQ(subs.size(), 1u);
  EXPECT_EQ(subs[0]["job_id"], "4242");
  EXPECT_EQ(subs[0]["runs"], nlohmann::json::array({"phi0.5_s1"}));
  EXPECT_NE(read_file(s.out / "slurm" / "array_1.sh").find("#SBATCH --array=0-0"),
            std::string::npos);
}

}  // namespace
}  // namespace densa

namespace densa {
namespace {

TEST(SweepCli, SecondSweepOnTheSameDirectoryIsRefusedAndAStaleLockTakenOver) {
  SmallSweep s;
  ASSERT_EQ(run_densa(s.args("--jobs 2")).code, 0);
  const auto manifest = read_file(s.out / "sweep.json");
  write_text(s.out / "sweep.lock",
             nlohmann::json{{"pid", ::getppid()}, {"host", ""}, {"start", 0}}.dump());
  auto r = run_densa(s.args());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("in use by another densa sweep"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(s.out / "sweep.json"), manifest);
  write_text(s.out / "sweep.lock",
             nlohmann::json{{"pid", 999999999}, {"host", ""}, {"start", 0}}.dump());
  r = run_densa(s.args("--jobs 2"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("taking over the stale lock"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(s.out / "sweep.lock"));  // released at the end
}

TEST(SweepCli, SweepTaskRunsSkipsOrRefusesOneRun) {
  SmallSweep s;
  ASSERT_EQ(run_densa(s.args("--jobs 2")).code, 0);
  const fs::path run = s.out / "phi0.5_s1";
  const auto summary = read_file(run / "summary.json");
  auto r = run_densa("sweep-task " + s.out.string() + " phi0.5_s1");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("phi0.5_s1: done"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(run / "summary.json"), summary);
  // Interrupted (no summary): resumed to the same result, to the bit (the steady statistics
  // from the rows read back from thermo.csv).
  fs::remove(run / "summary.json");
  r = run_densa("sweep-task " + s.out.string() + " phi0.5_s1");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("phi0.5_s1: resume (interrupted)"), std::string::npos) << r.output;
  EXPECT_EQ(nlohmann::json::parse(read_file(run / "summary.json"))["steady"],
            nlohmann::json::parse(summary)["steady"]);
  EXPECT_EQ(run_densa("sweep-task " + s.out.string() + " nosuchrun").code, 2);
  EXPECT_EQ(run_densa("sweep-task " + s.d.path.string() + " phi0.5_s1").code, 2);
}

}  // namespace
}  // namespace densa
