// The headless force-chain renderer (render/, docs/rendering.md): colours of known contacts
// read back from the picture, the cap, empty scenes, sizes, the GL binding check, slabs, the
// particles and the views. Scenes from frames and files, and the command: render_scene_test.cpp.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "engine/errors.hpp"
#include "io/frames.hpp"
#include "render/colormap.hpp"
#include "render/gl_binding_check.hpp"
#include "render/image.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/render_options.hpp"
#include "render/scene.hpp"
#include "tests/support/scratch_dir.hpp"

namespace fs = std::filesystem;
using densa::io::Vec3d;
using namespace densa::render;

namespace {

// One renderer for the whole suite: creating a context and compiling shaders costs ~0.3 s.
OffscreenRenderer& shared_renderer() {
  static OffscreenRenderer renderer(800, 600);
  return renderer;
}

struct ScratchDir : densa::testing_support::ScratchDir {
  ScratchDir() : densa::testing_support::ScratchDir("densa_render_") {}
};

constexpr double box_length = 10.0;

RenderOptions small_options() {
  RenderOptions o;
  o.width = 800;
  o.height = 600;
  o.title = "test";
  return o;
}

Vec3d midpoint(const ChainSegment& s) {
  return {0.5 * (s.from[0] + s.to[0]), 0.5 * (s.from[1] + s.to[1]), 0.5 * (s.from[2] + s.to[2])};
}

Rgb8 pixel_at(const OffscreenRenderer& r, const RgbImage& image, const Vec3d& p) {
  const auto xy = r.world_to_pixel(p);
  return image.at(static_cast<int>(std::floor(xy[0])), static_cast<int>(std::floor(xy[1])));
}

int max_channel_difference(const Rgb8& a, const Rgb8& b) {
  int d = 0;
  for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int{a[c]} - int{b[c]}));
  return d;
}

constexpr Rgb8 white{255, 255, 255};

}  // namespace

TEST(Render, SegmentMidpointHasColormapColourOfItsForce) {
  ForceChainScene scene;
  scene.box_length = box_length;
  scene.box_offset = 1.0;
  scene.segments = {
      {{1.0, 2.0, 5.0}, {4.0, 2.0, 5.0}, 0.05},
      {{6.0, 2.0, 5.0}, {9.0, 3.0, 5.0}, 0.2},
      {{1.0, 6.0, 5.0}, {3.0, 8.5, 5.0}, 0.33},
      {{6.0, 7.0, 5.0}, {9.0, 7.0, 4.0}, 0.47},
  };
  const RenderOptions options = small_options();
  OffscreenRenderer& r = shared_renderer();
  const RgbImage image = r.render(scene, options);
  for (const ChainSegment& s : scene.segments) {
    const Rgb8 got = pixel_at(r, image, midpoint(s));
    const Rgb8 want = force_colour(s.force, options.cap);
    EXPECT_LE(max_channel_difference(got, want), 3)
        << "force " << s.force << ": got (" << int{got[0]} << "," << int{got[1]} << ","
        << int{got[2]} << ") want (" << int{want[0]} << "," << int{want[1]} << "," << int{want[2]}
        << ")";
  }
  // Next to a chain (1 length unit away, ~8 tube radii) the background shows.
  EXPECT_EQ(pixel_at(r, image, {2.5, 3.0, 5.0}), white);
}

TEST(Render, ForcesAboveTheCapGetTheCapColour) {
  ForceChainScene scene;
  scene.box_length = box_length;
  scene.segments = {{{1.0, 3.0, 5.0}, {4.0, 3.0, 5.0}, 0.7},
                    {{6.0, 6.0, 5.0}, {9.0, 6.0, 5.0}, 30.0}};
  RenderOptions options = small_options();
  OffscreenRenderer& r = shared_renderer();
  const RgbImage image = r.render(scene, options);
  const Rgb8 a = pixel_at(r, image, midpoint(scene.segments[0]));
  const Rgb8 b = pixel_at(r, image, midpoint(scene.segments[1]));
  EXPECT_EQ(a, b);
  EXPECT_LE(max_channel_difference(a, force_colour(options.cap, options.cap)), 3);
  EXPECT_EQ(force_colour(0.7, 0.5), colormap_entry(colormap_size - 1));

  // With a higher cap the same forces differ.
  options.cap = 40.0;
  const RgbImage image2 = r.render(scene, options);
  EXPECT_GT(max_channel_difference(pixel_at(r, image2, midpoint(scene.segments[0])),
                                   pixel_at(r, image2, midpoint(scene.segments[1]))),
            20);
}

TEST(Render, ColourScaleIsSequentialAndClamped) {
  auto luminance = [](const Rgb8& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; };
  for (int k = 1; k < colormap_size; ++k) {
    EXPECT_LT(luminance(colormap_entry(k)), luminance(colormap_entry(k - 1))) << k;
  }
  EXPECT_EQ(colormap_index(-1.0, 0.5), 0);
  EXPECT_EQ(colormap_index(0.0, 0.5), 0);
  EXPECT_EQ(colormap_index(0.25, 0.5), colormap_size / 2);
  EXPECT_EQ(colormap_index(0.5, 0.5), colormap_size - 1);
  EXPECT_EQ(colormap_index(1e9, 0.5), colormap_size - 1);
}

TEST(Render, EmptyContactSetRendersTheBoxOnly) {
  ForceChainScene scene;
  scene.box_length = box_length;
  OffscreenRenderer& r = shared_renderer();
  const RgbImage image = r.render(scene, small_options());
  ASSERT_EQ(image.width, 800);
  ASSERT_EQ(image.height, 600);
  EXPECT_EQ(pixel_at(r, image, {5.0, 5.0, 5.0}), white);
  // The left edge of the cell (x = 0) is drawn in black.
  const Rgb8 edge = pixel_at(r, image, {0.0, 5.0, 10.0});
  EXPECT_LT(int{edge[0]} + edge[1] + edge[2], 3 * 128);

  // A scene with nothing at all (no box either) still renders.
  EXPECT_NO_THROW(r.render(ForceChainScene{}, small_options()));
}

TEST(Render, PictureHasTheAskedSize) {
  ScratchDir dir;
  ForceChainScene scene;
  scene.box_length = box_length;
  scene.segments = {{{1.0, 1.0, 5.0}, {9.0, 9.0, 5.0}, 0.3}};
  RenderOptions options = small_options();
  options.width = 640;
  options.height = 360;
  OffscreenRenderer& r = shared_renderer();
  const std::string png = (dir.path / "small.png").string();
  r.render_png(scene, options, png);
  RgbImage back = read_png(png);
  EXPECT_EQ(back.width, 640);
  EXPECT_EQ(back.height, 360);
  // The PNG holds what render() returns.
  const RgbImage direct = r.render(scene, options);
  EXPECT_EQ(direct.rgb, back.rgb);

  // The default size, and back.
  const std::string big = (dir.path / "default.png").string();
  r.render_png(scene, RenderOptions{}, big);
  back = read_png(big);
  EXPECT_EQ(back.width, 1600);
  EXPECT_EQ(back.height, 1200);
  EXPECT_EQ(r.render(scene, small_options()).width, 800);

  EXPECT_THROW(r.render_png(scene, options, (dir.path / "missing" / "x.png").string()),
               std::runtime_error);
}

TEST(Render, GlBindingCheckFailsCleanlyOnMismatchedAddresses) {
  int a = 0, b = 0;
  try {
    check_gl_binding(&a, &b);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("libOSMesa"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_gl_binding(nullptr, &b), std::runtime_error);
  EXPECT_THROW(check_gl_binding(&a, nullptr), std::runtime_error);
  EXPECT_NO_THROW(check_gl_binding(&a, &a));
  // This test binary is linked correctly.
  EXPECT_NO_THROW(check_gl_binding());
}

TEST(Render, WorksWithANonexistentDisplay) {
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  setenv("DISPLAY", ":99", 1);
  ForceChainScene scene;
  scene.box_length = box_length;
  scene.segments = {{{2.0, 5.0, 5.0}, {8.0, 5.0, 5.0}, 0.25}};
  {
    OffscreenRenderer fresh(320, 240);
    RenderOptions options = small_options();
    options.width = 320;
    options.height = 240;
    const RgbImage image = fresh.render(scene, options);
    EXPECT_LE(
        max_channel_difference(pixel_at(fresh, image, {5.0, 5.0, 5.0}), force_colour(0.25, 0.5)),
        3);
  }
  if (old) {
    setenv("DISPLAY", saved.c_str(), 1);
  } else {
    unsetenv("DISPLAY");
  }
}

TEST(Render, SlabKeepsOnlyContactsNearTheMidplane) {
  ForceChainScene scene;
  scene.box_length = box_length;
  scene.segments = {{{1.0, 3.0, 5.2}, {4.0, 3.0, 4.9}, 0.3},
                    {{6.0, 6.0, 1.0}, {9.0, 6.0, 1.5}, 0.3}};
  RenderOptions options = small_options();
  options.slab = 2.0;
  OffscreenRenderer& r = shared_renderer();
  const RgbImage image = r.render(scene, options);
  EXPECT_NE(pixel_at(r, image, midpoint(scene.segments[0])), white);
  EXPECT_EQ(pixel_at(r, image, midpoint(scene.segments[1])), white);
}

TEST(Render, ParticlesAreDrawnOnlyWhenAsked) {
  ForceChainScene scene;
  scene.box_length = box_length;
  scene.spheres = {{{3.0, 5.0, 5.0}, 1.0, false}, {{7.0, 5.0, 5.0}, 1.4, true}};
  RenderOptions options = small_options();
  OffscreenRenderer& r = shared_renderer();
  RgbImage image = r.render(scene, options);
  EXPECT_EQ(pixel_at(r, image, {3.0, 5.0, 5.0}), white);
  options.particles = true;
  image = r.render(scene, options);
  const Rgb8 passive = pixel_at(r, image, {3.0, 5.0, 5.0});
  const Rgb8 active = pixel_at(r, image, {7.0, 5.0, 5.0});
  EXPECT_NE(passive, white);
  EXPECT_LT(std::abs(int{passive[0]} - int{passive[2]}), 10);  // grey
  EXPECT_GT(int{active[2]}, int{active[0]} + 40);              // blue
}

TEST(Render, ScaledWidthMakesStrongChainsThicker) {
  ForceChainScene scene;
  scene.box_length = box_length;
  scene.segments = {{{1.0, 3.0, 5.0}, {9.0, 3.0, 5.0}, 0.02},
                    {{1.0, 7.0, 5.0}, {9.0, 7.0, 5.0}, 0.5}};
  RenderOptions options = small_options();
  options.scale_width = true;
  OffscreenRenderer& r = shared_renderer();
  const RgbImage image = r.render(scene, options);
  auto thickness = [&](double y) {
    const auto p = r.world_to_pixel({5.0, y, 5.0});
    const int x = static_cast<int>(p[0]);
    int n = 0;
    for (int row = 0; row < image.height; ++row) {
      if (std::abs(row - p[1]) < 40 && image.at(x, row) != white) ++n;
    }
    return n;
  };
  EXPECT_GT(thickness(7.0), 2 * thickness(3.0));
}

TEST(Render, IsoViewShowsTheChains) {
  ForceChainScene scene;
  scene.box_length = box_length;
  scene.segments = {{{2.0, 2.0, 2.0}, {8.0, 8.0, 8.0}, 0.4}};
  RenderOptions options = small_options();
  options.view = RenderOptions::View::iso;
  OffscreenRenderer& r = shared_renderer();
  const RgbImage image = r.render(scene, options);
  EXPECT_LE(max_channel_difference(pixel_at(r, image, {5.0, 5.0, 5.0}), force_colour(0.4, 0.5)), 3);
  // Every corner of the cell is inside the picture.
  for (int k = 0; k < 8; ++k) {
    const auto p = r.world_to_pixel(
        {(k & 1) * box_length, (k & 2) / 2 * box_length, (k & 4) / 4 * box_length});
    EXPECT_GT(p[0], 0.0);
    EXPECT_LT(p[0], 0.87 * options.width);
    EXPECT_GT(p[1], 0.0);
    EXPECT_LT(p[1], options.height);
  }
}
