// A sweep directory written by a densa that had fewer keys (its runs' config.toml without the
// sections added since, its manifest's hashes of that text) is the same sweep: `densa sweep` finds
// its runs done, as they are, while a run whose parameters differ still makes it another sweep
// (app/sweep_dir.hpp, with_recognised_configs; docs/sweeps.md).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/sweep_test_support.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::read_file;
using testing_support::run_densa;
using testing_support::write_text;

// config.toml without its [repulsion] section.
std::string without_repulsion(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '[') skipping = line == "[repulsion]";
    if (!skipping) out += line + "\n";
  }
  return out;
}

TEST(SweepFewerKeys, RunsWrittenWithoutTheNewKeysAreTheSameRuns) {
  const testing_support::ScratchDir d("sweep_fewer_keys_");
  write_text(d.path / "base.toml", testing_support::small_base(0.02));
  const fs::path file = d.path / "sweep.toml";
  write_text(file, "[sweep]\nbase = \"base.toml\"\n[sweep.grid]\n\"system.phi\" = [0.5, 0.51]\n");
  const fs::path out = d.path / "out";
  const std::string line = "sweep " + file.string() + " --out " + out.string() + " --jobs 2";
  const auto first = run_densa(line);
  ASSERT_EQ(first.code, 0) << first.output;
  const std::string table = run_densa("collect " + out.string()).output;

  // As an older densa left it: no [repulsion] in the configs, other hashes in the manifest.
  for (const char* run : {"phi0.5_s1", "phi0.51_s1"}) {
    const fs::path cfg = out / run / "config.toml";
    const std::string text = read_file(cfg);
    ASSERT_NE(text.find("[repulsion]"), std::string::npos);
    write_text(cfg, without_repulsion(text));
  }
  auto manifest = nlohmann::json::parse(read_file(out / "sweep.json"));
  for (auto& r : manifest["runs"]) r["config_hash"] = "00000000000000ff";
  write_text(out / "sweep.json", manifest.dump(2));

  const auto again = run_densa(line);
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("2 done, 0 to start, 0 to start over, 0 to resume"),
            std::string::npos)
      << again.output;
  EXPECT_EQ(run_densa("collect " + out.string()).output, table);

  // A run whose parameters are not this sweep's is still another sweep's.
  write_text(out / "sweep.json", manifest.dump(2));
  const fs::path cfg = out / "phi0.51_s1" / "config.toml";
  std::string text = read_file(cfg);
  const auto at = text.find("phi = ");
  text.replace(at, text.find('\n', at) - at, "phi = 0.45");
  write_text(cfg, text);
  const auto other = run_densa(line + " --dry-run");
  EXPECT_EQ(other.code, 2) << other.output;
  EXPECT_NE(other.output.find("holds a different sweep"), std::string::npos) << other.output;
}

}  // namespace
}  // namespace densa
