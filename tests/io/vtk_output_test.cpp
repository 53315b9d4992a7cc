// The VTK writers (io/vtk_writer.hpp) read back with VTK's own XML reader: arrays, types and
// values, boundary-crossing contacts as two half-segments, the sheared box and TimeValue.
// The series and their .pvd collections: tests/io/vtk_series_test.cpp.
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkAOSDataArrayTemplate.h>
#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkObject.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include "io/vtk_writer.hpp"
#include "tests/support/vtk_test_support.hpp"

namespace fs = std::filesystem;
using densa::io::Frame;
using densa::io::Vec3d;
using namespace densa::vtk_test;

namespace {

double length(const Vec3d& v) { return std::hypot(v[0], v[1], v[2]); }

Vec3d point(vtkUnstructuredGrid& grid, vtkIdType k) {
  Vec3d p{};
  grid.GetPoints()->GetPoint(k, p.data());
  return p;
}

// The array `name` must exist with VTK data type `type` and `components` components.
vtkDataArray* expect_array(vtkDataSetAttributes* data, const char* name, int type, int components) {
  vtkDataArray* array = data->GetArray(name);
  EXPECT_NE(array, nullptr) << name;
  if (array == nullptr) return nullptr;
  EXPECT_EQ(array->GetDataType(), type) << name;
  EXPECT_EQ(array->GetNumberOfComponents(), components) << name;
  return array;
}

void expect_vec3_array(vtkDataSetAttributes* data, const char* name,
                       const std::vector<Vec3d>& expected) {
  vtkDataArray* a = expect_array(data, name, VTK_DOUBLE, 3);
  if (a == nullptr) return;
  ASSERT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(expected.size())) << name;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(a->GetComponent(static_cast<vtkIdType>(k), c), expected[k][c]) << name << k;
    }
  }
}

template <class T>
void expect_scalar_array(vtkDataSetAttributes* data, const char* name, int type,
                         const std::vector<T>& expected) {
  vtkDataArray* a = expect_array(data, name, type, 1);
  if (a == nullptr) return;
  ASSERT_EQ(a->GetNumberOfTuples(), static_cast<vtkIdType>(expected.size())) << name;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    if constexpr (std::is_same_v<T, std::int64_t>) {
      // Through the Int64 array itself: GetComponent's double would hide high bits.
      auto* ints = vtkAOSDataArrayTemplate<vtkTypeInt64>::FastDownCast(a);
      ASSERT_NE(ints, nullptr) << name;
      EXPECT_EQ(ints->GetValue(static_cast<vtkIdType>(k)), expected[k]) << name << k;
    } else if constexpr (std::is_floating_point_v<T>) {
      EXPECT_DOUBLE_EQ(a->GetComponent(static_cast<vtkIdType>(k), 0), expected[k]) << name << k;
    } else {
      EXPECT_EQ(a->GetComponent(static_cast<vtkIdType>(k), 0), static_cast<double>(expected[k]))
          << name << k;
    }
  }
}

void expect_time_fields(vtkUnstructuredGrid& grid, const Frame& f) {
  vtkFieldData* fields = grid.GetFieldData();
  const std::pair<const char*, double> expected[] = {{"TimeValue", f.strain},
                                                     {"Time", f.time},
                                                     {"Strain", f.strain},
                                                     {"BoxLength", f.box.length},
                                                     {"BoxOffset", f.box.offset}};
  for (const auto& [name, value] : expected) {
    vtkDataArray* a = fields->GetArray(name);
    ASSERT_NE(a, nullptr) << name;
    EXPECT_EQ(a->GetDataType(), VTK_DOUBLE) << name;
    ASSERT_EQ(a->GetNumberOfTuples(), 1) << name;
    EXPECT_EQ(a->GetComponent(0, 0), value) << name;
  }
}

std::vector<std::string> array_names(vtkDataSetAttributes* data) {
  std::vector<std::string> names;
  for (int k = 0; k < data->GetNumberOfArrays(); ++k) names.emplace_back(data->GetArrayName(k));
  return names;
}

}  // namespace

TEST(VtkOutput, ParticlesRoundTripThroughVtkReader) {
  ScratchDir dir;
  const Frame f = test_frame();
  const fs::path file = dir.path / "particles_000000.vtu";
  densa::io::write_particles_vtu(f, file);
  ASSERT_TRUE(fs::exists(file));
  EXPECT_FALSE(has_tmp_files(dir.path));

  auto grid = read_vtu(file);
  const auto n = static_cast<vtkIdType>(f.particles.size());
  ASSERT_EQ(grid->GetNumberOfPoints(), n);
  ASSERT_EQ(grid->GetNumberOfCells(), n);
  for (vtkIdType k = 0; k < n; ++k) {
    EXPECT_EQ(grid->GetCellType(k), VTK_VERTEX);
    EXPECT_EQ(grid->GetCell(k)->GetPointId(0), k);
    EXPECT_EQ(point(*grid, k), f.particles.position[static_cast<std::size_t>(k)]);
  }
  vtkPointData* pd = grid->GetPointData();
  const std::vector<std::string> expected_names = {"id",        "type",
                                                   "radius",    "diameter",
                                                   "velocity",  "nonaffine_velocity",
                                                   "unwrapped", "nonaffine_displacement",
                                                   "omega",     "force",
                                                   "torque",    "active_direction",
                                                   "active",    "coordination"};
  EXPECT_EQ(array_names(pd), expected_names);

  const auto& p = f.particles;
  std::vector<double> diameter;
  for (double r : p.radius) diameter.push_back(2.0 * r);
  expect_scalar_array(pd, "id", VTK_TYPE_INT64, p.id);
  expect_scalar_array(pd, "type", VTK_INT, p.type);
  expect_scalar_array(pd, "radius", VTK_DOUBLE, p.radius);
  expect_scalar_array(pd, "diameter", VTK_DOUBLE, diameter);
  expect_vec3_array(pd, "velocity", p.velocity);
  expect_vec3_array(pd, "nonaffine_velocity", p.nonaffine_velocity);
  expect_vec3_array(pd, "unwrapped", p.unwrapped);
  expect_vec3_array(pd, "nonaffine_displacement", p.nonaffine_displacement);
  expect_vec3_array(pd, "omega", p.omega);
  expect_vec3_array(pd, "force", p.force);
  expect_vec3_array(pd, "torque", p.torque);
  expect_vec3_array(pd, "active_direction", p.active_direction);
  expect_scalar_array(pd, "active", VTK_INT, p.active);
  expect_scalar_array(pd, "coordination", VTK_INT, p.coordination);
  expect_time_fields(*grid, f);
}

TEST(VtkOutput, FilesAreAppendedZlibWithUInt64HeadersAndFixedWidthTypes) {
  ScratchDir dir;
  const fs::path file = dir.path / "particles.vtu";
  densa::io::write_particles_vtu(test_frame(), file);
  const std::string text = read_text(file);
  const std::string header = text.substr(0, text.find("<AppendedData"));
  EXPECT_NE(header.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(header.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(header.find("byte_order=\"LittleEndian\""), std::string::npos);
  EXPECT_NE(header.find("type=\"Int64\" Name=\"id\""), std::string::npos);
  EXPECT_NE(header.find("type=\"Int32\" Name=\"type\""), std::string::npos);
  EXPECT_NE(header.find("type=\"Float64\" Name=\"diameter\""), std::string::npos);
  EXPECT_EQ(header.find("format=\"ascii\""), std::string::npos);
  EXPECT_NE(text.find("<AppendedData encoding=\"raw\">"), std::string::npos);
}

TEST(VtkOutput, ContactsRoundTripThroughVtkReader) {
  ScratchDir dir;
  const Frame f = test_frame();
  const fs::path file = dir.path / "contacts_000000.vtu";
  densa::io::write_contacts_vtu(f, file, /*include_lubrication_pairs=*/false);
  auto grid = read_vtu(file);
  // Pair 0 one segment, pairs 1 and 2 two each, lubrication-only pair 3 left out.
  const std::vector<std::size_t> pair_of_cell = {0, 1, 1, 2, 2};
  const auto m = static_cast<vtkIdType>(pair_of_cell.size());
  ASSERT_EQ(grid->GetNumberOfCells(), m);
  ASSERT_EQ(grid->GetNumberOfPoints(), 2 * m);
  for (vtkIdType s = 0; s < m; ++s) {
    EXPECT_EQ(grid->GetCellType(s), VTK_LINE);
    vtkCell* cell = grid->GetCell(s);
    ASSERT_EQ(cell->GetNumberOfPoints(), 2);
    EXPECT_EQ(cell->GetPointId(0), 2 * s);  // each cell has its own two points
    EXPECT_EQ(cell->GetPointId(1), 2 * s + 1);
  }
  vtkCellData* cd = grid->GetCellData();
  const std::vector<std::string> expected_names = {
      "force", "force_magnitude", "fn", "ft", "overlap", "sliding", "lubrication_only", "i", "j"};
  EXPECT_EQ(array_names(cd), expected_names);
  EXPECT_EQ(grid->GetPointData()->GetNumberOfArrays(), 0);

  const auto& c = f.contacts;
  auto gather = [&](const auto& v) {
    std::vector<std::decay_t<decltype(v[0])>> out;
    for (std::size_t k : pair_of_cell) out.push_back(v[k]);
    return out;
  };
  std::vector<double> magnitude;
  for (std::size_t k : pair_of_cell) magnitude.push_back(length(c.force[k]));
  expect_vec3_array(cd, "force", gather(c.force));
  expect_scalar_array(cd, "force_magnitude", VTK_DOUBLE, magnitude);
  expect_scalar_array(cd, "fn", VTK_DOUBLE, gather(c.fn));
  expect_scalar_array(cd, "ft", VTK_DOUBLE, gather(c.ft));
  expect_scalar_array(cd, "overlap", VTK_DOUBLE, gather(c.overlap));
  expect_scalar_array(cd, "sliding", VTK_INT, gather(c.sliding));
  expect_scalar_array(cd, "lubrication_only", VTK_INT, gather(c.lubrication_only));
  expect_scalar_array(cd, "i", VTK_TYPE_INT64, gather(c.i));
  expect_scalar_array(cd, "j", VTK_TYPE_INT64, gather(c.j));
  expect_time_fields(*grid, f);

  // The plain contact runs centre to centre.
  EXPECT_EQ(point(*grid, 0), c.position_i[0]);
  EXPECT_EQ(point(*grid, 1), c.position_j[0]);
}

TEST(VtkOutput, BoundaryCrossingContactIsTwoHalfSegmentsTowardsTheImages) {
  ScratchDir dir;
  const Frame f = test_frame();
  const fs::path file = dir.path / "contacts.vtu";
  densa::io::write_contacts_vtu(f, file, false);
  auto grid = read_vtu(file);
  const auto& c = f.contacts;
  // Cells 1, 2: pair 1 (across y, Lees–Edwards); cells 3, 4: pair 2 (across x).
  for (const auto& [pair, first_cell] : {std::pair<std::size_t, vtkIdType>{1, 1}, {2, 3}}) {
    SCOPED_TRACE(pair);
    const Vec3d& r = c.separation[pair];
    const Vec3d& pi = c.position_i[pair];
    const Vec3d& pj = c.position_j[pair];
    const Vec3d a0 = point(*grid, 2 * first_cell), a1 = point(*grid, 2 * first_cell + 1);
    const Vec3d b0 = point(*grid, 2 * first_cell + 2), b1 = point(*grid, 2 * first_cell + 3);
    EXPECT_EQ(a0, pi);
    EXPECT_EQ(b0, pj);
    for (int d = 0; d < 3; ++d) {
      // i towards j's image (pi - r), j towards i's image (pj + r), half-way each.
      EXPECT_NEAR(a1[d] - a0[d], -0.5 * r[d], 1e-12);
      EXPECT_NEAR(b1[d] - b0[d], 0.5 * r[d], 1e-12);
    }
    const Vec3d da{a1[0] - a0[0], a1[1] - a0[1], a1[2] - a0[2]};
    const Vec3d db{b1[0] - b0[0], b1[1] - b0[1], b1[2] - b0[2]};
    EXPECT_NEAR(length(da), 0.5 * length(r), 1e-12);
    EXPECT_NEAR(length(db), 0.5 * length(r), 1e-12);
    // Neither half spans the box.
    EXPECT_LT(length(da), 0.5 * box_length);
    EXPECT_LT(length(db), 0.5 * box_length);
  }
  // The Lees–Edwards half from particle 2 (y = 9.5) ends at the top face y = L - 0.4 + ...
  EXPECT_NEAR(point(*grid, 3)[1], 9.9, 1e-12);
  EXPECT_NEAR(point(*grid, 3)[0], 5.1, 1e-12);
  EXPECT_NEAR(point(*grid, 5)[1], -0.1, 1e-12);
  EXPECT_NEAR(point(*grid, 5)[0], 2.1, 1e-12);
}

TEST(VtkOutput, LubricationOnlyPairsWrittenOnlyWhenAsked) {
  ScratchDir dir;
  const Frame f = test_frame();
  densa::io::write_contacts_vtu(f, dir.path / "without.vtu", false);
  densa::io::write_contacts_vtu(f, dir.path / "with.vtu", true);
  auto without = read_vtu(dir.path / "without.vtu");
  auto with = read_vtu(dir.path / "with.vtu");
  EXPECT_EQ(without->GetNumberOfCells(), 5);
  ASSERT_EQ(with->GetNumberOfCells(), 6);
  vtkDataArray* flag = with->GetCellData()->GetArray("lubrication_only");
  ASSERT_NE(flag, nullptr);
  for (vtkIdType s = 0; s < 5; ++s) EXPECT_EQ(flag->GetComponent(s, 0), 0.0);
  EXPECT_EQ(flag->GetComponent(5, 0), 1.0);
  EXPECT_EQ(with->GetCellData()->GetArray("overlap")->GetComponent(5, 0), -0.1);
  vtkDataArray* flag_without = without->GetCellData()->GetArray("lubrication_only");
  for (vtkIdType s = 0; s < 5; ++s) EXPECT_EQ(flag_without->GetComponent(s, 0), 0.0);
}

TEST(VtkOutput, BoxIsOneHexahedronWithTheTopFaceShiftedByTheOffset) {
  ScratchDir dir;
  const Frame f = test_frame();
  const fs::path file = dir.path / "box.vtu";
  densa::io::write_box_vtu(f, file);
  auto grid = read_vtu(file);
  ASSERT_EQ(grid->GetNumberOfCells(), 1);
  ASSERT_EQ(grid->GetNumberOfPoints(), 8);
  EXPECT_EQ(grid->GetCellType(0), VTK_HEXAHEDRON);
  const double l = box_length, d = box_offset;
  const std::vector<Vec3d> expected = {{0, 0, 0}, {l, 0, 0}, {l + d, l, 0}, {d, l, 0},
                                       {0, 0, l}, {l, 0, l}, {l + d, l, l}, {d, l, l}};
  vtkCell* hex = grid->GetCell(0);
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(point(*grid, hex->GetPointId(k)), expected[static_cast<std::size_t>(k)]) << k;
  }
  // The sheared cell spans L + offset in x, L in y and z.
  double bounds[6];
  hex->GetBounds(bounds);
  EXPECT_DOUBLE_EQ(bounds[1] - bounds[0], l + d);
  EXPECT_DOUBLE_EQ(bounds[3] - bounds[2], l);
  EXPECT_DOUBLE_EQ(bounds[5] - bounds[4], l);
  expect_time_fields(*grid, f);
}

TEST(VtkOutput, EmptyFrameWritesValidFiles) {
  ScratchDir dir;
  Frame f;
  f.strain = 1.5;
  f.box = {4.0, 0.5};
  densa::io::write_particles_vtu(f, dir.path / "p.vtu");
  densa::io::write_contacts_vtu(f, dir.path / "c.vtu", true);
  auto particles = read_vtu(dir.path / "p.vtu");
  auto contacts = read_vtu(dir.path / "c.vtu");
  EXPECT_EQ(particles->GetNumberOfPoints(), 0);
  EXPECT_EQ(contacts->GetNumberOfCells(), 0);
  expect_time_fields(*particles, f);
  expect_time_fields(*contacts, f);
}

TEST(VtkOutput, InconsistentFrameIsRejected) {
  ScratchDir dir;
  Frame f = test_frame();
  f.particles.omega.pop_back();
  EXPECT_THROW(densa::io::write_particles_vtu(f, dir.path / "p.vtu"), std::invalid_argument);
  f = test_frame();
  f.contacts.fn.pop_back();
  EXPECT_THROW(densa::io::write_contacts_vtu(f, dir.path / "c.vtu", false), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.path / "p.vtu"));
  EXPECT_FALSE(fs::exists(dir.path / "c.vtu"));
}

TEST(VtkOutput, UnwritableDirectoryThrowsAndLeavesNoFile) {
  ScratchDir dir;
  const fs::path file = dir.path / "missing" / "particles.vtu";
  vtkObject::GlobalWarningDisplayOff();  // the error VTK would print is expected here
  EXPECT_THROW(densa::io::write_particles_vtu(test_frame(), file), std::runtime_error);
  vtkObject::GlobalWarningDisplayOn();
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(dir.path / "missing" / "particles.vtu.tmp"));
}
