// `densa resume` end to end: a run to strain 2s resumed from a run to strain s gives the same
// thermo rows and .pvd entries as a straight run to 2s, with no duplicated or lost rows, and
// rows written after the checkpoint (a killed run) are dropped.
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

std::vector<std::string> lines(const fs::path& f) {
  std::vector<std::string> out;
  std::stringstream ss(read_file(f));
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

TEST(Resume, ContinuesExactlyWithoutDuplicatedOrLostRows) {
  const fs::path dir = fs::path(::testing::TempDir()) / "densa_resume";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = dir / "c.toml";
  std::ofstream(cfg) << "[system]\nn = 200\nphi = 0.5\n[active]\nfraction = 0.3\nforce = 1.0\n"
                        "persistence = 0.5\n[shear]\nstrain = 0.006\n[output]\n"
                        "thermo_every = 0.001\nvtk_every = 0.002\ncheckpoint_every = 0.002\n";
  ASSERT_EQ(densa("run " + cfg.string() + " --out " + (dir / "straight").string()), 0);
  ASSERT_EQ(densa("run " + cfg.string() + " --out " + (dir / "split").string() +
                  " --set shear.strain=0.003 --threads 1"),
            0);
  // Simulate a run killed after its checkpoint: a stale thermo row past the checkpoint strain.
  {
    std::ofstream(dir / "split" / "thermo.csv", std::ios::app)
        << lines(dir / "straight" / "thermo.csv")[5] << "\n";
  }
  ASSERT_EQ(densa("resume " + (dir / "split").string() + " --strain 0.006 --threads 2"), 0);
  const auto a = lines(dir / "straight" / "thermo.csv");
  const auto b = lines(dir / "split" / "thermo.csv");
  ASSERT_EQ(a.size(), 8u);  // header + strains 0, 0.001, ..., 0.006
  EXPECT_EQ(a, b);
  EXPECT_EQ(read_file(dir / "straight" / "particles.pvd"),
            read_file(dir / "split" / "particles.pvd"));
  EXPECT_EQ(read_file(dir / "straight" / "contacts.pvd"),
            read_file(dir / "split" / "contacts.pvd"));
  // The last frames are identical files: the same state was written.
  EXPECT_EQ(read_file(dir / "straight" / "particles_000003.vtu"),
            read_file(dir / "split" / "particles_000003.vtu"));
}

}  // namespace
}  // namespace densa
