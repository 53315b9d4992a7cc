// The sweep file (app/sweep_spec.hpp): the runs it describes, their directory names and configs,
// and its errors, which name the key, the file and the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "app/sweep_run_name.hpp"
#include "app/sweep_spec.hpp"
#include "engine/errors.hpp"
#include "io/config.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/sweep_test_support.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::ScratchDir;
using testing_support::write_text;

app::SweepSpec load(const ScratchDir& d, const std::string& sweep) {
  write_text(d.path / "base.toml", testing_support::small_base(0.2));
  write_text(d.path / "sweep.toml", sweep);
  return app::load_sweep(d.path / "sweep.toml");
}

// The InputError message of loading `sweep`, or "" when it loads.
std::string error_of(const ScratchDir& d, const std::string& sweep) {
  try {
    load(d, sweep);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> dirs(const app::SweepSpec& s) {
  std::vector<std::string> v;
  for (const auto& r : s.runs) v.push_back(r.dir);
  return v;
}

TEST(SweepSpec, GridIsTheCartesianProductTimesTheReplicas) {
  ScratchDir d("sweep_spec_");
  const auto s = load(d,
                      "[sweep]\nbase = \"base.toml\"\nreplicas = 2\n[sweep.set]\n"
                      "\"shear.strain\" = 0.3\n[sweep.grid]\n\"system.phi\" = [0.53, 0.56]\n"
                      "\"active.force\" = [0.25, 0.75, 3.0]\n");
  ASSERT_EQ(s.runs.size(), 12u);
  EXPECT_EQ(s.varied_keys, (std::vector<std::string>{"system.phi", "active.force"}));
  EXPECT_EQ(s.runs[0].dir, "phi0.53_fa0.25_s1");
  EXPECT_EQ(s.runs[1].dir, "phi0.53_fa0.25_s2");
  EXPECT_EQ(s.runs[2].dir, "phi0.53_fa0.75_s1");
  EXPECT_EQ(s.runs[11].dir, "phi0.56_fa3_s2");
  for (const auto& r : s.runs) {
    EXPECT_EQ(r.params.shear.strain, 0.3);
    EXPECT_EQ(r.params.system.n, 100);  // from the base
    EXPECT_EQ(r.params.output.dir, r.dir);
  }
  EXPECT_EQ(s.runs[3].params.system.phi, 0.53);
  EXPECT_EQ(s.runs[3].params.active.force, 0.75);
  EXPECT_EQ(s.runs[3].params.system.seed, 2);
  EXPECT_EQ(s.runs[11].params.system.phi, 0.56);
  EXPECT_EQ(s.runs[11].params.active.force, 3.0);
}

TEST(SweepSpec, EachRunsConfigTextReadsBackToItsParameters) {
  ScratchDir d("sweep_spec_");
  const auto s = load(d,
                      "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n\"system.phi\" = [0.5, 0.52]\n"
                      "\"system.fractions\" = [[0.3, 0.7], [0.5, 0.5]]\n");
  ASSERT_EQ(s.runs.size(), 4u);
  EXPECT_EQ(s.runs[0].dir, "phi0.5_fractions0.3-0.7_s1");
  for (const auto& r : s.runs) {
    const auto back = io::parse_config(r.config_toml, "config.toml", {});
    EXPECT_EQ(io::config_to_toml(back), r.config_toml);
    EXPECT_EQ(back.system.phi, r.params.system.phi);
    EXPECT_EQ(back.output.dir, r.dir);
  }
  std::set<std::uint64_t> hashes;
  for (const auto& r : s.runs) hashes.insert(r.config_hash);
  EXPECT_EQ(hashes.size(), 4u);
}

TEST(SweepSpec, RangesByStepAndLogSpacedHitRoundValuesAndTheirEnds) {
  ScratchDir d("sweep_spec_");
  const auto s = load(d,
                      "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n"
                      "\"system.phi\" = { from = 0.5, to = 0.58, step = 0.01 }\n");
  ASSERT_EQ(s.runs.size(), 9u);
  EXPECT_EQ(s.runs[3].params.system.phi, 0.53);  // not 0.5 + 3 * 0.01 = 0.53000000000000003
  EXPECT_EQ(s.runs[3].dir, "phi0.53_s1");
  EXPECT_EQ(s.runs[8].params.system.phi, 0.58);
  const auto l = load(d,
                      "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n"
                      "\"active.force\" = { from = 0.1, to = 10.0, num = 5, log = true }\n");
  ASSERT_EQ(l.runs.size(), 5u);
  const double expect[] = {0.1, 0.316227766017, 1.0, 3.16227766017, 10.0};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(l.runs[k].params.active.force, expect[k]) << k;
  EXPECT_EQ(dirs(l), (std::vector<std::string>{"fa0.1_s1", "fa0.316228_s1", "fa1_s1",
                                               "fa3.16228_s1", "fa10_s1"}));
  // Linear by count, and integer keys take integer ranges.
  const auto n = load(d,
                      "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n"
                      "\"system.n\" = { from = 100, to = 300, num = 3 }\n");
  ASSERT_EQ(n.runs.size(), 3u);
  EXPECT_EQ(n.runs[1].params.system.n, 200);
  EXPECT_EQ(n.runs[2].dir, "n300_s1");
}

TEST(SweepSpec, ZippedAxesVaryTogetherAsOneAxisOfTheGrid) {
  ScratchDir d("sweep_spec_");
  const auto s = load(d,
                      "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n\"system.phi\" = [0.5, 0.52]\n"
                      "[[sweep.zip]]\n\"active.fraction\" = [0.1, 0.3]\n"
                      "\"active.persistence\" = { from = 0.5, to = 1.0, step = 0.5 }\n");
  EXPECT_EQ(dirs(s),
            (std::vector<std::string>{"phi0.5_ca0.1_tau0.5_s1", "phi0.5_ca0.3_tau1_s1",
                                      "phi0.52_ca0.1_tau0.5_s1", "phi0.52_ca0.3_tau1_s1"}));
  EXPECT_EQ(s.runs[1].params.active.fraction, 0.3);
  EXPECT_EQ(s.runs[1].params.active.persistence, 1.0);
}

TEST(SweepSpec, ExplicitPointsComeAfterTheGridAndDottedKeysWork) {
  ScratchDir d("sweep_spec_");
  const auto s = load(d,
                      "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\nsystem.phi = [0.5]\n"
                      "[[sweep.point]]\nsystem.phi = 0.52\nactive.force = 1.5\n"
                      "[[sweep.point]]\n\"contact.friction\" = 0.0\n");
  EXPECT_EQ(dirs(s), (std::vector<std::string>{"phi0.5_s1", "phi0.52_fa1.5_s1", "mu0_s1"}));
  EXPECT_EQ(s.varied_keys,
            (std::vector<std::string>{"system.phi", "active.force", "contact.friction"}));
  EXPECT_EQ(s.runs[2].params.system.phi, 0.5);  // the base's
  EXPECT_EQ(s.runs[2].params.contact.friction, 0.0);
  // Without grid or points: one state point (here with three seeds).
  const auto one = load(d, "[sweep]\nbase = \"base.toml\"\nreplicas = 3\n");
  EXPECT_EQ(dirs(one), (std::vector<std::string>{"s1", "s2", "s3"}));
}

TEST(SweepSpec, SlurmTableIsRead) {
  ScratchDir d("sweep_spec_");
  const auto s = load(d,
                      "[sweep]\nbase = \"base.toml\"\n[sweep.slurm]\npartition = \"short\"\n"
                      "time = \"04:00:00\"\naccount = \"rheo\"\nextra = [\"--mem=2G\"]\n"
                      "signal_seconds = 300\nmax_parallel = 8\n");
  EXPECT_EQ(s.slurm.partition, "short");
  EXPECT_EQ(s.slurm.time, "04:00:00");
  EXPECT_EQ(s.slurm.account, "rheo");
  EXPECT_EQ(s.slurm.extra, (std::vector<std::string>{"--mem=2G"}));
  EXPECT_EQ(s.slurm.signal_seconds, 300);
  EXPECT_EQ(s.slurm.max_parallel, 8);
}

// Each bad sweep file: the message names what is wrong and where (file and line).
TEST(SweepSpec, BadSweepFilesAreRefusedNamingTheKeyTheFileAndTheLine) {
  ScratchDir d("sweep_spec_");
  const std::string head = "[sweep]\nbase = \"base.toml\"\n";
  struct Case {
    std::string text;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {head + "bogus = 1\n", {"sweep.bogus", "line 3"}},
      {head + "[sweep.grid]\n\"system.bogus\" = [1]\n", {"system.bogus", "line 4", "sweep.toml"}},
      {head + "[sweep.grid]\n\"system.n\" = [100, 10.5]\n", {"system.n", "line 4", "integer"}},
      {head + "[sweep.set]\n\"system.phi\" = \"dense\"\n", {"system.phi", "line 4", "number"}},
      {head + "[sweep.grid]\n\"system.phi\" = []\n", {"empty grid", "system.phi", "line 4"}},
      {head + "[sweep.grid]\n", {"empty grid", "line 3"}},
      {head + "[sweep.grid]\n\"system.phi\" = 0.5\n", {"system.phi", "array", "line 4"}},
      {head + "[sweep.grid]\n\"system.phi\" = [0.5,\n  0.8]\n",
       {"system.phi", "line 5", "phi0.8_s1"}},
      {"[sweep]\nbase = \"missing.toml\"\n", {"missing.toml", "does not exist", "line 2"}},
      {"[sweep]\nreplicas = 2\n", {"sweep.base", "missing"}},
      {head + "[[sweep.point]]\n\"system.phi\" = 0.5\n[[sweep.point]]\n\"system.phi\" = 0.5\n",
       {"same directory", "phi0.5_s1", "line 4 and at line 6"}},
      {head + "[sweep.grid]\n\"system.phi\" = [0.5600001, 0.56000001]\n",
       {"same directory", "phi0.56_s1"}},
      {head + "[[sweep.zip]]\n\"active.force\" = [1, 2]\n\"active.fraction\" = [0.1]\n",
       {"active.fraction", "line 5", "as many values"}},
      {head + "replicas = 2\n[sweep.set]\n\"system.seed\" = 4\n", {"system.seed", "replicas"}},
      {head + "[sweep.set]\n\"system.phi\" = 0.5\n[sweep.grid]\n\"system.phi\" = [0.5, 0.52]\n",
       {"system.phi", "both set (line 4) and varied (line 6)"}},
      {head + "[sweep.grid]\n\"system.phi\" = { from = 0.5, to = 0.4, step = 0.01 }\n",
       {"system.phi", "step", "line 4"}},
      {head + "[sweep.grid]\n\"active.force\" = { from = 0.0, to = 1.0, num = 3, log = true }\n",
       {"active.force", "positive", "line 4"}},
      {head + "[sweep.grid]\n\"system.phi\" = { from = 0.5, to = 0.6, stride = 1 }\n",
       {"stride", "line 4"}},
      {head + "[sweep.set]\n\"output.dir\" = \"x\"\n", {"output.dir", "line 4"}},
      {head + "[sweep.slurm]\nqueue = \"x\"\n", {"sweep.slurm.queue", "line 4"}},
      {head + "[other]\n", {"[other]", "line 3"}},
      {head + "[sweep.grid\n", {"sweep.toml line 3"}},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(d, c.text);
    EXPECT_FALSE(msg.empty()) << "accepted:\n" << c.text;
    for (const auto& e : c.expect)
      EXPECT_NE(msg.find(e), std::string::npos) << e << " not in: " << msg;
  }
}

TEST(SweepSpec, ShortNamesOfKeys) {
  EXPECT_EQ(app::key_label("system.phi"), "phi");
  EXPECT_EQ(app::key_label("active.force"), "fa");
  EXPECT_EQ(app::key_label("active.fraction"), "ca");
  EXPECT_EQ(app::key_label("active.persistence"), "tau");
  EXPECT_EQ(app::key_label("contact.friction"), "mu");
  EXPECT_EQ(app::key_label("shear.rate"), "rate");
}

}  // namespace
}  // namespace densa
