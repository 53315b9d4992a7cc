// Force-chain scenes from in-run frames and from a run's .vtu output (render/load_scene.hpp):
// boundary pairs as half-segments, lubrication pairs left out, missing frames and files named;
// and the `render` command's exit codes and --size parsing.
#include <filesystem>
#include <fstream>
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
#include "render/image.hpp"
#include "render/load_scene.hpp"
#include "render/render_command.hpp"
#include "render/render_options.hpp"
#include "render/scene.hpp"
#include "tests/support/scratch_dir.hpp"

namespace fs = std::filesystem;
using densa::io::Vec3d;
using namespace densa::render;

namespace {

struct ScratchDir : densa::testing_support::ScratchDir {
  ScratchDir() : densa::testing_support::ScratchDir("densa_render_scene_") {}
};

}  // namespace

TEST(RenderScene, SceneFromFrameSplitsBoundaryPairsAndSkipsLubrication) {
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

TEST(RenderScene, LoadSceneReadsAHandWrittenVtu) {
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

TEST(RenderScene, LoadSceneNamesTheMissingFrameOrFile) {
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

TEST(RenderScene, CommandWritesAPngOrReturnsTwo) {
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

TEST(RenderScene, ParseSize) {
  EXPECT_EQ(parse_size("1600x1200"), (std::pair{1600, 1200}));
  EXPECT_FALSE(parse_size("1600"));
  EXPECT_FALSE(parse_size("0x10"));
  EXPECT_FALSE(parse_size("16x12a"));
  EXPECT_FALSE(parse_size("-16x12"));
}
