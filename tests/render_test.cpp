// The headless force-chain renderer (render/, docs/rendering.md): colours of known contacts
// read back from the picture, the cap, empty scenes, sizes, the GL binding check, scenes from
// .vtu output and from in-run frames, and the `render` command's exit codes.
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkLongLongArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "engine/errors.hpp"
#include "io/frames.hpp"
#include "render/colormap.hpp"
#include "render/gl_binding_check.hpp"
#include "render/image.hpp"
#include "render/load_scene.hpp"
#include "render/offscreen_renderer.hpp"
#include "render/render_command.hpp"
#include "render/render_options.hpp"
#include "render/scene.hpp"

namespace fs = std::filesystem;
using densa::io::Vec3d;
using namespace densa::render;

namespace {

// One renderer for the whole suite: creating a context and compiling shaders costs ~0.3 s.
OffscreenRenderer& shared_renderer() {
  static OffscreenRenderer renderer(800, 600);
  return renderer;
}

struct ScratchDir {
  fs::path path;
  ScratchDir() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    path = fs::path(testing::TempDir()) /
           ("densa_render_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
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

TEST(Render, SceneFromFrameSplitsBoundaryPairsAndSkipsLubrication) {
  densa::io::Frame f;
  f.strain = 0.75;
  f.box = {10.0, 2.0};
  f.particles.position = {{1.0, 1.0, 1.0}, {2.5, 1.0, 1.0}, {9.5, 1.0, 1.0}};
  f.particles.radius = {1.0, 1.0, 1.4};
  f.particles.active = {0, 1, 0};
  auto& c = f.contacts;
  // 0-1 plain, 0-2 across x (separation -1.5 instead of -8.5), 1-2 lubrication only.
  c.position_i = {{1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, {2.5, 1.0, 1.0}};
  c.position_j = {{2.5, 1.0, 1.0}, {9.5, 1.0, 1.0}, {9.5, 1.0, 1.0}};
  c.separation = {{-1.5, 0.0, 0.0}, {1.5, 0.0, 0.0}, {-7.0, 0.0, 0.0}};
  c.force = {{0.3, 0.4, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  c.fn = {0.5, 1.0, 0.0};
  c.ft = {0.0, 0.0, 0.0};
  c.overlap = {0.5, 0.9, -0.1};
  c.sliding = {0, 0, 0};
  c.lubrication_only = {0, 0, 1};
  c.i = {0, 0, 1};
  c.j = {1, 2, 2};
  const ForceChainScene scene = scene_from_frame(f);
  ASSERT_EQ(scene.segments.size(), 3u);
  EXPECT_DOUBLE_EQ(scene.segments[0].force, 0.5);
  EXPECT_DOUBLE_EQ(scene.segments[1].force, 1.0);
  EXPECT_DOUBLE_EQ(scene.segments[2].force, 1.0);
  EXPECT_DOUBLE_EQ(scene.segments[1].to[0], 0.25);   // 1.0 - 1.5 / 2
  EXPECT_DOUBLE_EQ(scene.segments[2].to[0], 10.25);  // 9.5 + 1.5 / 2
  EXPECT_DOUBLE_EQ(scene.box_length, 10.0);
  EXPECT_DOUBLE_EQ(scene.box_offset, 2.0);
  EXPECT_DOUBLE_EQ(scene.strain, 0.75);
  ASSERT_EQ(scene.spheres.size(), 3u);
  EXPECT_TRUE(scene.spheres[1].active);
  EXPECT_DOUBLE_EQ(scene.spheres[2].radius, 1.4);
}

namespace {

void add_field(vtkUnstructuredGrid& g, const char* name, double v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(v);
  g.GetFieldData()->AddArray(a);
}

void write_vtu(vtkUnstructuredGrid& g, const fs::path& file) {
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(&g);
  w->SetFileName(file.c_str());
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  w->SetHeaderTypeToUInt64();
  ASSERT_EQ(w->Write(), 1) << file;
}

// contacts_000002.vtu (3 line cells, the last lubrication-only), particles_000002.vtu (2
// vertices) and contacts.pvd listing a first frame and this one.
void write_run(const fs::path& dir) {
  {
    vtkNew<vtkUnstructuredGrid> g;
    vtkNew<vtkPoints> pts;
    const double p[6][3] = {{1, 1, 5}, {3, 1, 5}, {4, 4, 5}, {4, 6, 5}, {7, 7, 5}, {8, 8, 5}};
    for (const auto& q : p) pts->InsertNextPoint(q);
    g->SetPoints(pts);
    for (vtkIdType c = 0; c < 3; ++c) {
      const vtkIdType ids[2] = {2 * c, 2 * c + 1};
      g->InsertNextCell(VTK_LINE, 2, ids);
    }
    vtkNew<vtkDoubleArray> force, magnitude, fn, ft, overlap;
    force->SetName("force");
    force->SetNumberOfComponents(3);
    const double fv[3][3] = {{0.1, 0.0, 0.0}, {0.0, 0.3, 0.4}, {0.0, 0.0, 0.0}};
    for (const auto& v : fv) force->InsertNextTuple(v);
    magnitude->SetName("force_magnitude");
    for (double m : {0.1, 0.5, 0.0}) magnitude->InsertNextValue(m);
    fn->SetName("fn");
    ft->SetName("ft");
    overlap->SetName("overlap");
    for (double v : {0.1, 0.5, 0.0}) fn->InsertNextValue(v);
    for (int k = 0; k < 3; ++k) ft->InsertNextValue(0.0);
    for (double v : {0.01, 0.02, -0.1}) overlap->InsertNextValue(v);
    vtkNew<vtkIntArray> sliding, lubrication;
    sliding->SetName("sliding");
    lubrication->SetName("lubrication_only");
    for (int v : {0, 1, 0}) sliding->InsertNextValue(v);
    for (int v : {0, 0, 1}) lubrication->InsertNextValue(v);
    vtkNew<vtkLongLongArray> i, j;
    i->SetName("i");
    j->SetName("j");
    for (long long v : {0, 2, 4}) i->InsertNextValue(v);
    for (long long v : {1, 3, 5}) j->InsertNextValue(v);
    for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{force, magnitude, fn, ft, overlap,
                                                                sliding, lubrication, i, j}) {
      g->GetCellData()->AddArray(a);
    }
    add_field(*g, "TimeValue", 1.25);
    add_field(*g, "Time", 1250.0);
    add_field(*g, "BoxLength", 12.0);
    add_field(*g, "BoxOffset", 2.5);
    write_vtu(*g, dir / "contacts_000002.vtu");
  }
  {
    vtkNew<vtkUnstructuredGrid> g;
    vtkNew<vtkPoints> pts;
    pts->InsertNextPoint(1, 1, 5);
    pts->InsertNextPoint(3, 1, 5);
    g->SetPoints(pts);
    for (vtkIdType k = 0; k < 2; ++k) g->InsertNextCell(VTK_VERTEX, 1, &k);
    vtkNew<vtkDoubleArray> radius;
    radius->SetName("radius");
    radius->InsertNextValue(1.0);
    radius->InsertNextValue(1.4);
    vtkNew<vtkIntArray> active;
    active->SetName("active");
    active->InsertNextValue(1);
    active->InsertNextValue(0);
    g->GetPointData()->AddArray(radius);
    g->GetPointData()->AddArray(active);
    add_field(*g, "TimeValue", 1.25);
    write_vtu(*g, dir / "particles_000002.vtu");
  }
  std::ofstream(dir / "contacts.pvd")
      << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n"
         "    <DataSet timestep=\"0.5\" group=\"\" part=\"0\" file=\"contacts_000001.vtu\"/>\n"
         "    <DataSet timestep=\"1.25\" group=\"\" part=\"0\" file=\"contacts_000002.vtu\"/>\n"
         "  </Collection>\n"
         "</VTKFile>\n";
  std::ofstream(dir / "summary.json")
      << R"({"config": {"system": {"phi": 0.55}, "contact": {"friction": 1.0},
            "active": {"fraction": 0.2, "force": 0.5, "persistence": 1.0}}})";
}

}  // namespace

TEST(Render, LoadSceneReadsAHandWrittenVtu) {
  ScratchDir dir;
  write_run(dir.path);
  for (const fs::path& source : {dir.path, dir.path / "contacts_000002.vtu"}) {
    SCOPED_TRACE(source.string());
    const ForceChainScene scene =
        source == dir.path ? load_scene(source, {std::nullopt, 1.3}) : load_scene(source);
    ASSERT_EQ(scene.segments.size(), 2u);  // the lubrication-only cell is not drawn
    EXPECT_DOUBLE_EQ(scene.segments[0].force, 0.1);
    EXPECT_DOUBLE_EQ(scene.segments[1].force, 0.5);
    EXPECT_EQ(scene.segments[1].from, (Vec3d{4.0, 4.0, 5.0}));
    EXPECT_EQ(scene.segments[1].to, (Vec3d{4.0, 6.0, 5.0}));
    EXPECT_DOUBLE_EQ(scene.box_length, 12.0);
    EXPECT_DOUBLE_EQ(scene.box_offset, 2.5);
    EXPECT_DOUBLE_EQ(scene.strain, 1.25);
    ASSERT_EQ(scene.spheres.size(), 2u);
    EXPECT_TRUE(scene.spheres[0].active);
    EXPECT_FALSE(scene.spheres[1].active);
    EXPECT_DOUBLE_EQ(scene.spheres[1].radius, 1.4);
    EXPECT_NE(scene.label.find("= 0.55"), std::string::npos) << scene.label;
    EXPECT_NE(scene.label.find("C_a = 0.2"), std::string::npos) << scene.label;
  }
  EXPECT_TRUE(load_scene(dir.path, {}, /*with_particles=*/false).spheres.empty());
}

TEST(Render, LoadSceneNamesTheMissingFrameOrFile) {
  ScratchDir dir;
  write_run(dir.path);
  EXPECT_THROW(load_scene(dir.path, {std::size_t{5}, std::nullopt}), densa::InputError);
  EXPECT_THROW(load_scene(dir.path, {std::nullopt, 40.0}), densa::InputError);
  // Frame 0 is listed in contacts.pvd but its file does not exist.
  try {
    load_scene(dir.path, {std::size_t{0}, std::nullopt});
    FAIL() << "no exception";
  } catch (const densa::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contacts_000001.vtu"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_scene(dir.path / "nothing_here"), densa::InputError);
  std::ofstream(dir.path / "garbage.vtu") << "not xml at all";
  EXPECT_THROW(load_scene(dir.path / "garbage.vtu"), densa::InputError);
}

TEST(Render, CommandWritesAPngOrReturnsTwo) {
  ScratchDir dir;
  write_run(dir.path);
  RenderCommandArgs args;
  args.input = dir.path.string();
  args.out = (dir.path / "chains.png").string();
  args.size = "400x300";
  args.particles = true;
  EXPECT_EQ(run_render_command(args), 0);
  const RgbImage image = read_png(args.out);
  EXPECT_EQ(image.width, 400);
  EXPECT_EQ(image.height, 300);

  RenderCommandArgs bad = args;
  bad.size = "400by300";
  EXPECT_EQ(run_render_command(bad), 2);
  bad = args;
  bad.input = (dir.path / "missing.vtu").string();
  EXPECT_EQ(run_render_command(bad), 2);
  bad = args;
  bad.frame = 7;
  EXPECT_EQ(run_render_command(bad), 2);
  bad = args;
  bad.view = "top";
  EXPECT_EQ(run_render_command(bad), 2);
  bad = args;
  bad.out = (dir.path / "no_dir" / "x.png").string();
  EXPECT_EQ(run_render_command(bad), 2);

  RenderCommandArgs movie = args;
  movie.movie = true;
  movie.from = 1.0;
  movie.out = (dir.path / "movie.png").string();
  EXPECT_EQ(run_render_command(movie), 0);
  EXPECT_TRUE(fs::exists(dir.path / "movie_0000.png"));
  EXPECT_FALSE(fs::exists(dir.path / "movie_0001.png"));
}

TEST(Render, ParseSize) {
  EXPECT_EQ(parse_size("1600x1200"), (std::pair{1600, 1200}));
  EXPECT_FALSE(parse_size("1600"));
  EXPECT_FALSE(parse_size("0x10"));
  EXPECT_FALSE(parse_size("16x12a"));
  EXPECT_FALSE(parse_size("-16x12"));
}
