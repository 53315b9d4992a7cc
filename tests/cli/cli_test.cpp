// The command-line contract (README, "Running"): exit codes, messages naming the problem, nothing
// written on bad input, a diagnostic and the earlier output kept after a physical failure.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sched.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "tests/support/cli_helpers.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;

using testing_support::run_densa;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("densa_cli_" + name);
  fs::remove_all(d);
  return d;
}

fs::path write_config(const fs::path& dir, const std::string& text) {
  fs::create_directories(dir);
  const fs::path f = dir / "config.toml";
  std::ofstream(f) << text;
  return f;
}

TEST(Cli, UnknownKeyExitsWithCode2AndWritesNothing) {
  const auto dir = scratch("unknown");
  const auto cfg = write_config(dir, "[system]\nn = 200\nbogus = 1\n");
  const auto out = dir / "out";
  const auto r = run_densa("run " + cfg.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("system.bogus"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, BadValuesAreRefusedWithCode2) {
  const auto dir = scratch("bad");
  const auto cfg = write_config(dir, "[system]\nn = 200\n");
  for (const std::string set : {"system.phi=0.8", "system.n=-5", "contact.kn=-1", "run.dt=0.05",
                                "system.phi=0.69", "run.prefetch=sometimes"}) {
    const auto out = dir / "out";
    const auto r = run_densa("run " + cfg.string() + " --out " + out.string() + " --set " + set);
    EXPECT_EQ(r.code, 2) << set << ": " << r.output;
    EXPECT_NE(r.output.find(set.substr(0, set.find('='))), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << set;
  }
  EXPECT_EQ(run_densa("run /nonexistent/config.toml").code, 2);
  // A directory name that is not UTF-8 could not be written into summary.json: refused first.
  const auto bad =
      run_densa("run " + cfg.string() + " --out \"$(printf '" + (dir / "x").string() + "\\377')\"");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("UTF-8"), std::string::npos) << bad.output;
  EXPECT_EQ(run_densa("run " + cfg.string() + " --no-such-flag").code, 2);
  EXPECT_EQ(run_densa("resume /nonexistent/dir").code, 2);
}

TEST(Cli, ExplosionStopsWithCode3AndKeepsTheOutput) {
  const auto dir = scratch("explode");
  // A time step far beyond the contact limit, forced: overlaps blow up.
  const auto cfg =
      write_config(dir,
                   "[system]\nn = 200\nphi = 0.6\n[lubrication]\nenabled = false\n"
                   "[run]\ndt = 0.2\nforce = true\n[shear]\nstrain = 1.0\nrate = 0.01\n"
                   "[output]\nthermo_every = 0.002\ncheckpoint_every = 0\n");
  const auto out = dir / "out";
  const auto r = run_densa("run " + cfg.string() + " --out " + out.string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("step"), std::string::npos);
  EXPECT_NE(r.output.find("particles"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "failure.txt"));
  EXPECT_TRUE(fs::exists(out / "thermo.csv"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(Cli, ShortRunWritesThermoSummaryAndCheckpoint) {
  const auto dir = scratch("short");
  // 300 particles: above the size below which loops run serially (engine/parallel/parallel.hpp).
  const auto cfg = write_config(dir,
                                "[system]\nn = 300\nphi = 0.45\n[shear]\nstrain = 0.004\n"
                                "[output]\nthermo_every = 0.001\ncheckpoint_every = 0.002\n");
  const auto out = dir / "out";
  const auto r = run_densa("run " + cfg.string() + " --out " + out.string() +
                           " --threads 2 --set run.prefetch=on");
  ASSERT_EQ(r.code, 0) << r.output;
  // The end-of-run table says what the force pass prefetched.
  EXPECT_NE(r.output.find("Prefetch (on): partners and particle fields on, pair records on"),
            std::string::npos)
      << r.output;
  for (const char* f : {"thermo.csv", "summary.json", "checkpoint.bin", "config.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "thermo.csv");
  std::string header;
  std::getline(in, header);
  for (const char* col : {"strain", "time", "eta_r", "eta_r_contact", "eta_r_hydro", "sigma_xy",
                          "pressure", "mu", "J", "z", "n_fc", "theta_s", "max_overlap"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 5);  // strain 0, 0.001, ..., 0.004
  EXPECT_NE(r.output.find("particle-steps/s"), std::string::npos);
  // With two threads, how the pair list is split between them (engine/parallel/pair_ranges.hpp).
  EXPECT_NE(r.output.find("Pair list split between threads: "), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(testing_support::read_file(out / "summary.json"));
  const auto shares = summary.at("timings").at("pair_shares").get<std::vector<double>>();
  ASSERT_EQ(shares.size(), 2u);
  EXPECT_NEAR(shares[0] + shares[1], 1.0, 1e-12);
  EXPECT_TRUE(summary.at("timings").at("pair_rebalances").is_number_integer());
  EXPECT_EQ(summary.at("timings").at("thread_phases").size(), 2u);
  // And what the two threads spent waiting for each other (engine::TeamWaits).
  EXPECT_NE(r.output.find("Threads waiting for one another: "), std::string::npos) << r.output;
  const auto& waits = summary.at("timings").at("team_waits");
  EXPECT_GT(waits.at("team_seconds").get<double>(), 0.0);
  const double share = waits.at("share").get<double>();
  EXPECT_GE(share, 0.0);
  EXPECT_LT(share, 1.0);
  EXPECT_NEAR(share * waits.at("team_seconds").get<double>(),
              waits.at("after_opening").get<double>() + waits.at("after_pairs").get<double>() +
                  waits.at("at_end").get<double>(),
              1e-9);
}

// `densa bench` on a checkpoint: the run's own state, no packing; its physics cannot be changed.
TEST(Cli, BenchRunsFromACheckpointAndRefusesSetOnIt) {
  const auto dir = scratch("bench_checkpoint");
  const auto cfg = write_config(dir,
                                "[system]\nn = 300\nphi = 0.50\n[shear]\nstrain = 0.002\n"
                                "[output]\nthermo_every = 0.001\n");
  const auto out = dir / "out";
  ASSERT_EQ(run_densa("run " + cfg.string() + " --out " + out.string()).code, 0);
  const auto ckpt = (out / "checkpoint.bin").string();
  const auto json = dir / "bench.json";
  const auto r =
      run_densa("bench " + ckpt + " --threads 1 2 --steps 20 --warmup 2 --per-thread --json " +
                json.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string j = testing_support::read_file(json);
  EXPECT_NE(j.find("\"n\": 300"), std::string::npos) << j;
  EXPECT_NE(j.find("\"threads\": 2"), std::string::npos) << j;
  EXPECT_NE(r.output.find("part-steps/s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("thread 1, us per step: drift "), std::string::npos) << r.output;
  // Each entry's waits, split as in summary.json: none on 1 thread; on 2, their parts add up to
  // the share of the team's seconds.
  const auto entries = nlohmann::json::parse(j);
  ASSERT_EQ(entries.size(), 2u) << j;
  for (const auto& e : entries) {
    const auto& w = e.at("team_waits");
    const double parts = w.at("after_opening").get<double>() + w.at("after_pairs").get<double>() +
                         w.at("at_end").get<double>();
    if (e.at("threads") == 1) {
      EXPECT_EQ(w.at("team_seconds").get<double>(), 0.0) << e.dump();
      EXPECT_EQ(parts, 0.0) << e.dump();
      EXPECT_TRUE(e.at("thread_phases").empty()) << e.dump();
    } else {
      EXPECT_GT(w.at("team_seconds").get<double>(), 0.0) << e.dump();
      EXPECT_NEAR(w.at("share").get<double>() * w.at("team_seconds").get<double>(), parts, 1e-9);
      EXPECT_EQ(w.at("share").get<double>(), e.at("team_wait_share").get<double>());
      // Per thread, its parts' times (engine::ThreadPhases): its waits are the team's, split.
      const auto& threads = e.at("thread_phases");
      ASSERT_EQ(threads.size(), 2u) << e.dump();
      for (const char* wait : {"after_opening", "after_pairs", "at_end"}) {
        const std::string key = std::string("wait_") + wait;
        EXPECT_NEAR(threads[0].at(key).get<double>() + threads[1].at(key).get<double>(),
                    w.at(wait).get<double>(), 1e-9)
            << key;
      }
      for (const auto& t : threads) EXPECT_GT(t.at("pairs").get<double>(), 0.0) << e.dump();
    }
  }
  const auto bad = run_densa("bench " + ckpt + " --steps 5 --set system.n=1000");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--set"), std::string::npos) << bad.output;
  const auto missing = run_densa("bench " + (dir / "nothing.bin").string() + " --steps 5");
  EXPECT_EQ(missing.code, 2) << missing.output;
  // Rounds: every entry once per round, 1 thread once on each CPU the process may use (as
  // this one), then the summary with 2 threads' ratio to 1 thread. 1500 particle-steps are
  // 5 steps of these 300 particles.
  cpu_set_t mine;
  CPU_ZERO(&mine);
  ASSERT_EQ(sched_getaffinity(0, sizeof mine, &mine), 0);
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &mine)) cpus.push_back(c);
  const auto rounds_json = dir / "rounds.json";
  const auto rounds = run_densa("bench " + ckpt + " --threads 1 2 --per-cpu --rounds 2 " +
                                "--particle-steps 1500 --json " + rounds_json.string());
  ASSERT_EQ(rounds.code, 0) << rounds.output;
  EXPECT_NE(rounds.output.find("Over 2 rounds"), std::string::npos) << rounds.output;
  EXPECT_NE(rounds.output.find("/ 1 thread"), std::string::npos) << rounds.output;
  const auto rows = nlohmann::json::parse(testing_support::read_file(rounds_json));
  const std::size_t per_round = cpus.size() + 1;
  ASSERT_EQ(rows.size(), 2 * per_round) << rows.dump();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::size_t e = k % per_round;
    EXPECT_EQ(rows[k].at("round"), k / per_round + 1) << k;
    EXPECT_EQ(rows[k].at("steps"), 5) << k;
    EXPECT_EQ(rows[k].at("threads"), e < cpus.size() ? 1 : 2) << k;
    EXPECT_EQ(rows[k].at("cpu"), e < cpus.size() ? cpus[e] : -1) << k;
    if (e < cpus.size()) {
      EXPECT_EQ(rows[k].at("ran_on_cpu"), cpus[e]) << k;
    }
  }
  const auto no_rounds = run_densa("bench " + ckpt + " --rounds 0");
  EXPECT_EQ(no_rounds.code, 2) << no_rounds.output;
  EXPECT_NE(no_rounds.output.find("--rounds"), std::string::npos) << no_rounds.output;
}

}  // namespace
}  // namespace densa
