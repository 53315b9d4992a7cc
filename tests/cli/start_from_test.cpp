// `densa run CONFIG --from RUN_DIR|CHECKPOINT` (app/start_from.hpp): the saved state goes on
// under new parameters from the saved strain, the system cannot change, and a sweep can start
// its runs from a saved run.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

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

struct Saved {
  ScratchDir d{"start_from_"};
  fs::path base = d.path / "base.toml";
  fs::path passive = d.path / "passive";
  Saved() {
    write_text(base, testing_support::small_base(0.2));
    const auto r = run_densa("run " + base.string() + " --out " + passive.string());
    EXPECT_EQ(r.code, 0) << r.output;
  }
  testing_support::CliResult from(const std::string& out, const std::string& sets) const {
    return run_densa("run " + base.string() + " --out " + (d.path / out).string() + " --from " +
                     passive.string() + " " + sets);
  }
};

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(StartFrom, TheSavedStateGoesOnFromItsStrainWithItsContacts) {
  Saved s;
  const auto r = s.from("same", "--set shear.strain=0.3");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto rows = parse_csv(read_file(s.d.path / "same" / "thermo.csv"));
  const auto saved = parse_csv(read_file(s.passive / "thermo.csv"));
  // The first row is the saved state at strain 0.2, the last at 0.3.
  EXPECT_EQ(rows.at(0, "strain"), "0.2");
  EXPECT_DOUBLE_EQ(std::stod(rows.rows.back()[rows.col("strain")]), 0.3);
  const std::size_t last = saved.rows.size() - 1;
  ASSERT_EQ(saved.at(last, "strain"), "0.2");
  // Same positions (overlaps, contacts) bit for bit; the stresses, re-evaluated with the
  // full-step velocities (not the half-step ones of the saved step), within 1 %. Without the
  // springs carried over the tangential contact forces would be gone.
  for (const char* q : {"max_overlap", "z", "n_fc"})
    EXPECT_EQ(rows.at(0, q), saved.at(last, q)) << q;
  for (const char* q : {"eta_r", "eta_r_contact", "eta_r_hydro", "pressure"})
    EXPECT_LT(rel(std::stod(rows.at(0, q)), std::stod(saved.at(last, q))), 0.01) << q;
  const auto summary = nlohmann::json::parse(read_file(s.d.path / "same" / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  // The steady window: half-way between the saved strain and the end.
  EXPECT_DOUBLE_EQ(summary["config"]["analysis"]["steady_start"].get<double>(), 0.25);
}

TEST(StartFrom, NewActivityActsFromTheSavedState) {
  Saved s;
  ASSERT_EQ(s.from("active",
                   "--set shear.strain=0.25 --set active.fraction=0.5 "
                   "--set active.force=2.0")
                .code,
            0);
  const auto rows = parse_csv(read_file(s.d.path / "active" / "thermo.csv"));
  const auto passive = parse_csv(read_file(s.passive / "thermo.csv"));
  EXPECT_NE(std::stod(rows.at(1, "pressure_active")), 0.0);
  EXPECT_EQ(std::stod(passive.at(1, "pressure_active")), 0.0);
  // Deterministic: the same command gives the same bits.
  ASSERT_EQ(s.from("active2",
                   "--set shear.strain=0.25 --set active.fraction=0.5 "
                   "--set active.force=2.0")
                .code,
            0);
  EXPECT_EQ(read_file(s.d.path / "active2" / "thermo.csv"),
            read_file(s.d.path / "active" / "thermo.csv"));
}

TEST(StartFrom, WhatCannotChangeIsRefusedWithExit2AndNothingWritten) {
  Saved s;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--set system.n=120", "system.n"},
      {"--set system.phi=0.52", "system.phi"},
      {"--set 'system.radii=[1.0, 1.2]'", "system.radii"},
      {"--set 'system.fractions=[0.3, 0.7]'", "system.fractions"},
      {"--set shear.strain=0.2", "must exceed the saved state's strain 0.2"},
  };
  for (const auto& [sets, expect] : cases) {
    const auto r = s.from("bad", "--set shear.strain=0.3 " + sets);
    EXPECT_EQ(r.code, 2) << sets << r.output;
    EXPECT_NE(r.output.find(expect), std::string::npos) << expect << " not in " << r.output;
    EXPECT_FALSE(fs::exists(s.d.path / "bad")) << sets;
  }
  const auto missing =
      run_densa("run " + s.base.string() + " --out " + (s.d.path / "bad").string() + " --from " +
                (s.d.path / "nowhere").string());
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_FALSE(fs::exists(s.d.path / "bad"));
  const auto self = run_densa("run " + s.base.string() + " --out " + s.passive.string() +
                              " --from " + s.passive.string() + " --set shear.strain=0.3");
  EXPECT_EQ(self.code, 2) << self.output;
}

TEST(StartFrom, SweepStartsItsRunsFromANamedRun) {
  Saved s;
  write_text(s.d.path / "sweep.toml",
             "[sweep]\nbase = \"base.toml\"\nfrom = \"passive\"\n[sweep.set]\n"
             "\"shear.strain\" = 0.25\n\"active.fraction\" = 0.5\n[sweep.grid]\n"
             "\"active.force\" = [0.5, 2.0]\n");
  const fs::path out = s.d.path / "out";
  const auto r =
      run_densa("sweep " + (s.d.path / "sweep.toml").string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* run : {"fa0.5_s1", "fa2_s1"}) {
    EXPECT_NE(read_file(out / run / "densa.log").find("--from"), std::string::npos);
    EXPECT_EQ(parse_csv(read_file(out / run / "thermo.csv")).at(0, "strain"), "0.2");
  }
  // A from-state the runs cannot start from: exit 2 naming the line, nothing created.
  write_text(s.d.path / "bad.toml",
             "[sweep]\nbase = \"base.toml\"\nfrom = \"passive\"\n[sweep.grid]\n"
             "\"system.phi\" = [0.52]\n");
  const auto bad = run_densa("sweep " + (s.d.path / "bad.toml").string() + " --out " +
                             (s.d.path / "badout").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad.toml line 3: run 'phi0.52_s1'"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("system.phi"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(s.d.path / "badout"));
}

}  // namespace
}  // namespace densa
