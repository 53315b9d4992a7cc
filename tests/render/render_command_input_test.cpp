// `densa render` on what a user may hand it by mistake: a particles or box file instead of the
// contacts (refused, exit 2, no picture), a size outside the limits (the limits named), a
// directory as --out (exit 2); and the segment count it prints is that of the picture, --slab
// included.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "render/load_scene.hpp"
#include "render/render_command.hpp"
#include "tests/support/cli_helpers.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::run_densa;

// A real run with two frames of every series: 100 spheres to strain 0.002, made once for the
// suite (ctest runs each test in its own process, and each then makes its own).
class RenderCommandInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::path(::testing::TempDir()) / ("render_input_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path cfg = dir_ / "c.toml";
    std::ofstream(cfg) << "[system]\nn = 100\nphi = 0.55\n[shear]\nstrain = 0.002\n"
                          "[output]\nthermo_every = 0.001\nvtk_every = 0.002\n"
                          "checkpoint_every = 0\n";
    const auto r = run_densa("run " + cfg.string() + " --out " + run().string());
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static fs::path run() { return dir_ / "run"; }
  static fs::path scratch() { return dir_; }

 private:
  static inline fs::path dir_;
};

TEST_F(RenderCommandInput, ParticlesAndBoxFilesAreRefusedWithCode2AndNoPicture) {
  for (const std::string input :
       {"particles_000001.vtu", "box_000001.vtu", "particles.pvd", "box.pvd"}) {
    const fs::path png = scratch() / "wrong.png";
    const auto r = run_densa("render " + (run() / input).string() + " --out " + png.string());
    EXPECT_EQ(r.code, 2) << input << ": " << r.output;
    EXPECT_NE(r.output.find("not a contacts file"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("contacts_NNNNNN.vtu"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(png)) << input;
  }
  const auto ok = run_densa("render " + (run() / "contacts_000001.vtu").string() + " --out " +
                            (scratch() / "right.png").string() + " --size 320x240");
  EXPECT_EQ(ok.code, 0) << ok.output;
}

TEST_F(RenderCommandInput, PrintedSegmentCountIsThatOfTheSlab) {
  const render::ForceChainScene scene = render::load_scene(run());
  ASSERT_GT(scene.box_length, 0.0);
  const double slab = 0.3 * scene.box_length;
  std::size_t in = 0;
  for (const auto& s : scene.segments)
    in += std::abs(0.5 * (s.from[2] + s.to[2]) - 0.5 * scene.box_length) <= 0.5 * slab;
  ASSERT_GT(in, 0u);
  ASSERT_LT(in, scene.segments.size());

  const fs::path png = scratch() / "slab.png";
  const auto all =
      run_densa("render " + run().string() + " --out " + png.string() + " --size 320x240");
  ASSERT_EQ(all.code, 0) << all.output;
  EXPECT_NE(all.output.find("(" + std::to_string(scene.segments.size()) + " contact segments"),
            std::string::npos)
      << all.output;
  const auto cut = run_densa("render " + run().string() + " --out " + png.string() +
                             " --size 320x240 --slab " + std::to_string(slab));
  ASSERT_EQ(cut.code, 0) << cut.output;
  EXPECT_NE(cut.output.find("(" + std::to_string(in) + " of " +
                            std::to_string(scene.segments.size()) + " contact segments"),
            std::string::npos)
      << cut.output;
}

TEST_F(RenderCommandInput, SizeOutsideTheLimitsIsRefusedNamingThem) {
  for (const std::string size : {"1x1", "15x100", "100x16385", "800"}) {
    const auto r = run_densa("render " + run().string() + " --out " +
                             (scratch() / "s.png").string() + " --size " + size);
    EXPECT_EQ(r.code, 2) << size << ": " << r.output;
    EXPECT_NE(r.output.find("--size '" + size + "'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(std::to_string(render::min_image_side) + " to " +
                            std::to_string(render::max_image_side)),
              std::string::npos)
        << r.output;
  }
}

TEST_F(RenderCommandInput, DirectoryAsOutIsRefusedWithCode2) {
  const fs::path out_dir = scratch() / "pictures";
  fs::create_directories(out_dir);
  for (const std::string& out :
       {out_dir.string() + "/", out_dir.string(), (scratch() / "no_such_dir").string() + "/"}) {
    for (const std::string movie : {"", " --movie"}) {
      const auto r = run_densa("render " + run().string() + " --out " + out + movie);
      EXPECT_EQ(r.code, 2) << out << movie << ": " << r.output;
      EXPECT_NE(r.output.find("--out " + out), std::string::npos) << r.output;
    }
  }
  EXPECT_TRUE(fs::is_empty(out_dir));
}

}  // namespace
}  // namespace densa
