// A sweep survives being killed: SIGKILL of `densa sweep` (its runs get SIGTERM as their
// parent-death signal), SIGKILL of one run, SIGTERM of the sweep (exit 4). The next `densa sweep`
// resumes each interrupted run from its checkpoint and the table equals, bit for bit, that of
// the same sweep run without interruption. Failed runs are rerun only with --retry-failed; and
// `densa collect` tells every state a run can be in.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/sweep_test_support.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::parse_csv;
using testing_support::processes_in;
using testing_support::read_file;
using testing_support::run_densa;
using testing_support::ScratchDir;
using testing_support::start_densa;
using testing_support::wait_for;
using testing_support::write_text;

const std::string kSweep =
    "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n\"system.phi\" = [0.5, 0.51, 0.52]\n";

struct Sweeps {
  ScratchDir d{"sweep_restart_"};
  fs::path file = d.path / "sweep.toml";
  explicit Sweeps(double strain = 0.4, const std::string& sweep = kSweep) {
    write_text(d.path / "base.toml", testing_support::small_base(strain));
    write_text(file, sweep);
  }
  std::vector<std::string> args(const fs::path& out, int jobs) const {
    return {"sweep", file.string(), "--out", out.string(), "--jobs", std::to_string(jobs)};
  }
  std::string line(const fs::path& out, int jobs) const {
    std::string s;
    for (const auto& a : args(out, jobs)) s += a + " ";
    return s;
  }
  // The table of the sweep run without interruption.
  std::string reference() const {
    const fs::path out = d.path / "reference";
    const auto r = run_densa(line(out, 2));
    EXPECT_EQ(r.code, 0) << r.output;
    return run_densa("collect " + out.string()).output;
  }
};

bool has_checkpoint(const fs::path& run) { return fs::exists(run / "checkpoint.bin"); }

// After a kill: the runs that have outputs but no checkpoint start over, which needs
// `densa run --overwrite`.
bool needs_overwrite(const fs::path& out) {
  for (const auto& e : fs::directory_iterator(out))
    if (e.is_directory() && fs::exists(e.path() / "thermo.csv") && !has_checkpoint(e.path()))
      return true;
  return false;
}

int wait_exit(pid_t pid) {
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

TEST(SweepRestart, SweepKilledOutrightIsResumedToTheSameTable) {
  Sweeps s;
  const std::string reference = s.reference();
  const fs::path out = s.d.path / "killed";
  const pid_t sweep = start_densa(s.args(out, 2), s.d.path / "killed.log");
  ASSERT_TRUE(wait_for(
      [&] { return has_checkpoint(out / "phi0.5_s1") && has_checkpoint(out / "phi0.51_s1"); },
      120));
  ::kill(sweep, SIGKILL);
  wait_exit(sweep);
  // Its runs get SIGTERM as their parent-death signal and stop.
  EXPECT_TRUE(wait_for([&] { return processes_in(out).empty(); }, 60));
  const auto killed = parse_csv(run_densa("collect " + out.string()).output);
  ASSERT_EQ(killed.rows.size(), 3u);
  EXPECT_EQ(killed.at(0, "status"), "interrupted");
  EXPECT_EQ(killed.at(1, "status"), "interrupted");
  EXPECT_EQ(killed.at(2, "status"), "not started");
  if (needs_overwrite(out) && !testing_support::densa_run_has_overwrite())
    GTEST_SKIP() << "a run was killed before its first checkpoint and densa run has no "
                    "--overwrite";
  const auto r = run_densa(s.line(out, 2));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 to resume"), std::string::npos) << r.output;
  EXPECT_NE(read_file(out / "phi0.5_s1" / "densa.log").find("densa resume phi0.5_s1"),
            std::string::npos);
  EXPECT_EQ(run_densa("collect " + out.string()).output, reference);
}

TEST(SweepRestart, RunKilledOutrightIsResumedByTheNextSweep) {
  Sweeps s(0.4, "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n\"system.phi\" = [0.5, 0.52]\n");
  const std::string reference = s.reference();
  const fs::path out = s.d.path / "killed";
  const pid_t sweep = start_densa(s.args(out, 1), s.d.path / "killed.log");
  ASSERT_TRUE(wait_for([&] { return has_checkpoint(out / "phi0.5_s1"); }, 120));
  const auto runs = processes_in(out);
  ASSERT_EQ(runs.size(), 1u);
  ::kill(runs[0], SIGKILL);
  // The sweep records the kill, goes on with the other run and ends with 4 (interrupted).
  EXPECT_EQ(wait_exit(sweep), 4) << read_file(s.d.path / "killed.log");
  const auto exit = nlohmann::json::parse(read_file(out / "phi0.5_s1" / "exit.json"));
  EXPECT_EQ(exit["signal"], SIGKILL);
  const auto t = parse_csv(run_densa("collect " + out.string()).output);
  EXPECT_EQ(t.at(0, "status"), "interrupted");
  EXPECT_EQ(t.at(1, "status"), "done");
  const auto r = run_densa(s.line(out, 1));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("1 done, 0 to start, 0 to start over, 1 to resume"), std::string::npos)
      << r.output;
  EXPECT_EQ(run_densa("collect " + out.string()).output, reference);
}

TEST(SweepRestart, SigtermStopsTheSweepWithExit4AndTheNextOneFinishesIt) {
  Sweeps s;
  const std::string reference = s.reference();
  const fs::path out = s.d.path / "stopped";
  const pid_t sweep = start_densa(s.args(out, 2), s.d.path / "stopped.log");
  ASSERT_TRUE(wait_for(
      [&] { return has_checkpoint(out / "phi0.5_s1") && has_checkpoint(out / "phi0.51_s1"); },
      120));
  ::kill(sweep, SIGTERM);
  EXPECT_EQ(wait_exit(sweep), 4);
  const std::string log = read_file(s.d.path / "stopped.log");
  EXPECT_NE(log.find("signal 15 received: stopping 2 runs"), std::string::npos) << log;
  EXPECT_NE(log.find("1 not started"), std::string::npos) << log;
  EXPECT_TRUE(processes_in(out).empty());  // the sweep waited for its runs
  for (const char* run : {"phi0.5_s1", "phi0.51_s1"}) {
    // With the run's own SIGTERM handling it exits 4 after its checkpoint; without, SIGTERM
    // ends it and its last periodic checkpoint is the one resumed.
    const auto exit = nlohmann::json::parse(read_file(out / run / "exit.json"));
    EXPECT_TRUE(exit.value("code", -1) == 4 || exit.value("signal", 0) == SIGTERM) << exit.dump();
  }
  if (needs_overwrite(out) && !testing_support::densa_run_has_overwrite())
    GTEST_SKIP() << "a run was stopped before its first checkpoint and densa run has no "
                    "--overwrite";
  const auto r = run_densa(s.line(out, 2));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(run_densa("collect " + out.string()).output, reference);
}

TEST(SweepRestart, FailedRunIsRerunOnlyWithRetryFailed) {
  // The second point blows up (a time step far beyond the contact limit, forced).
  Sweeps s(0.1,
           "[sweep]\nbase = \"base.toml\"\n[[sweep.point]]\n\"contact.friction\" = 1.0\n"
           "[[sweep.point]]\n\"contact.friction\" = 0.5\n\"run.dt\" = 0.2\n\"run.force\" = true\n"
           "\"lubrication.enabled\" = false\n\"system.phi\" = 0.6\n");
  const fs::path out = s.d.path / "out";
  auto r = run_densa(s.line(out, 2));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("FAILED mu0.5_dt0.2_forceon_luboff_phi0.6_s1"), std::string::npos)
      << r.output;
  const fs::path failed = out / "mu0.5_dt0.2_forceon_luboff_phi0.6_s1";
  auto t = parse_csv(run_densa("collect " + out.string()).output);
  EXPECT_EQ(t.at(0, "status"), "done");
  EXPECT_EQ(t.at(1, "status"), "failed");
  EXPECT_EQ(t.at(1, "exit_code"), "3");
  const std::string log = read_file(failed / "densa.log");
  r = run_densa(s.line(out, 2));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("1 failed (--retry-failed reruns them)"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(failed / "densa.log"), log);  // not rerun
  if (!testing_support::densa_run_has_overwrite())
    GTEST_SKIP() << "this densa run has no --overwrite (the run-directory contract), which "
                    "starting a run over needs";
  r = run_densa(s.line(out, 2) + " --retry-failed");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("1 to start over"), std::string::npos) << r.output;
  EXPECT_GT(read_file(failed / "densa.log").size(), log.size());
}

TEST(SweepRestart, CollectTellsEveryStateOfARun) {
  Sweeps s(0.05,
           "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n"
           "\"system.phi\" = [0.5, 0.51, 0.52, 0.53, 0.54]\n");
  const fs::path out = s.d.path / "out";
  ASSERT_EQ(run_densa(s.line(out, 2)).code, 0);
  // phi0.5: done, with a steady mean that is not a number (null in summary.json).
  auto summary = nlohmann::json::parse(read_file(out / "phi0.5_s1" / "summary.json"));
  summary["steady"]["eta_r"]["mean"] = nullptr;
  write_text(out / "phi0.5_s1" / "summary.json", summary.dump());
  // phi0.51: running (a live process holds its lock: this one).
  write_text(out / "phi0.51_s1" / "densa.lock",
             nlohmann::json{{"pid", ::getpid()}, {"host", ""}, {"start", 0}}.dump());
  // phi0.52: interrupted (no summary, a checkpoint).
  fs::remove(out / "phi0.52_s1" / "summary.json");
  // phi0.53: failed with exit 2 (a resume refused its checkpoint).
  fs::remove(out / "phi0.53_s1" / "summary.json");
  write_text(out / "phi0.53_s1" / "exit.json", "{\"command\": \"resume\", \"code\": 2}");
  // phi0.54: not started.
  fs::remove_all(out / "phi0.54_s1");
  const auto c = run_densa("collect " + out.string());
  ASSERT_EQ(c.code, 0) << c.output;
  const auto t = parse_csv(c.output);
  ASSERT_EQ(t.rows.size(), 5u);
  EXPECT_EQ(t.at(0, "status"), "done");
  EXPECT_EQ(t.at(0, "eta_r_mean"), "NaN");
  EXPECT_NE(t.at(0, "z_mean"), "NaN");
  EXPECT_EQ(t.at(1, "status"), "running");
  EXPECT_EQ(t.at(2, "status"), "interrupted");
  EXPECT_EQ(t.at(2, "eta_r_mean"), "NaN");  // no summary: no data
  EXPECT_DOUBLE_EQ(std::stod(t.at(2, "strain")), 0.05);
  EXPECT_EQ(t.at(3, "status"), "failed");
  EXPECT_EQ(t.at(3, "exit_code"), "2");
  EXPECT_EQ(t.at(4, "status"), "not started");
  EXPECT_EQ(t.at(4, "strain"), "NaN");
  EXPECT_EQ(t.at(4, "theta_s_mean"), "NaN");
  // A lock whose process is gone is stale: not running.
  write_text(out / "phi0.51_s1" / "densa.lock",
             nlohmann::json{{"pid", 999999999}, {"host", ""}, {"start", 0}}.dump());
  EXPECT_EQ(parse_csv(run_densa("collect " + out.string()).output).at(1, "status"), "done");
}

}  // namespace
}  // namespace densa
