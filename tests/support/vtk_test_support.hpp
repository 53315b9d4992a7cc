// What the VTK output tests share (tests/io/vtk_output_test.cpp, tests/io/vtk_series_test.cpp): a
// scratch directory, a small frame with every kind of contact, and reading files back.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include "io/frames.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa::vtk_test {

namespace fs = std::filesystem;
using io::Frame;
using io::Vec3d;

// A scratch directory named densa_vtk_<test>_<pid>.
struct ScratchDir : testing_support::ScratchDir {
  ScratchDir() : testing_support::ScratchDir("densa_vtk_") {}
};

constexpr double box_length = 10.0;
constexpr double box_offset = 3.0;

struct ContactSpec {
  std::size_t i, j;
  Vec3d separation;  // minimum-image r_i - r_j
  Vec3d force;
  double overlap;
  std::int32_t sliding;
  std::int32_t lubrication_only;
};

// Seven particles and four pairs:
//   0: 0-1 plain contact
//   1: 2-3 across the y boundary: 3's image above is at (2.2 + offset, 0.3 + L) = (5.2, 10.3)
//   2: 4-5 across the x boundary: 5's image is at (10.3, 5.2)
//   3: 1-6 lubrication-only, plain
inline Frame test_frame() {
  Frame f;
  f.time = 12.5;
  f.strain = 0.375;
  f.box = {box_length, box_offset};
  auto& p = f.particles;
  p.position = {{1, 1, 1},   {2, 1, 1},     {5, 9.5, 5}, {2.2, 0.3, 5},
                {9.8, 5, 5}, {0.3, 5.2, 5}, {3.3, 1, 1}};
  const std::size_t n = p.position.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k);
    p.velocity.push_back({x, 0.5 * x, -x});
    p.nonaffine_velocity.push_back({0.1 * x, 0.2, 0.3});
    p.unwrapped.push_back({p.position[k][0] + 20.0 * x, p.position[k][1] - 10.0, p.position[k][2]});
    p.nonaffine_displacement.push_back({0.5 * x, -0.25, 0.125 * x});
    p.omega.push_back({0.0, 0.0, -0.5 * x});
    p.force.push_back({1e-3 * x, -2.0, 3.5});
    p.torque.push_back({0.0, x * x, 0.0});
    p.active_direction.push_back(k % 2 ? Vec3d{0.0, 0.0, 0.0} : Vec3d{0.6, 0.8, 0.0});
    p.radius.push_back(k % 2 ? 0.7 : 0.5);
    p.id.push_back((std::int64_t{1} << 40) + 100 + static_cast<std::int64_t>(k));
    p.type.push_back(static_cast<std::int32_t>(k % 2));
    p.active.push_back(k % 2 ? 0 : 1);
    p.coordination.push_back(static_cast<std::int32_t>(k + 1));
  }
  const std::vector<ContactSpec> specs = {
      {0, 1, {-1.0, 0.0, 0.0}, {-0.3, 0.04, 0.0}, 0.2, 0, 0},
      {2, 3, {5 - 5.2, 9.5 - 10.3, 0.0}, {0.1, 0.2, -0.05}, 0.01, 1, 0},
      {4, 5, {9.8 - 10.3, 5 - 5.2, 0.0}, {0.0, 0.0, 0.25}, 0.03, 0, 0},
      {1, 6, {-1.3, 0.0, 0.0}, {0.0, 0.0, 0.0}, -0.1, 0, 1},
  };
  auto& c = f.contacts;
  for (const ContactSpec& s : specs) {
    c.position_i.push_back(p.position[s.i]);
    c.position_j.push_back(p.position[s.j]);
    c.separation.push_back(s.separation);
    c.force.push_back(s.force);
    c.fn.push_back(0.9 * std::hypot(s.force[0], s.force[1], s.force[2]));
    c.ft.push_back(0.1 * std::hypot(s.force[0], s.force[1], s.force[2]));
    c.overlap.push_back(s.overlap);
    c.sliding.push_back(s.sliding);
    c.lubrication_only.push_back(s.lubrication_only);
    c.i.push_back(p.id[s.i]);
    c.j.push_back(p.id[s.j]);
  }
  return f;
}

inline vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const fs::path& file) {
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(file.c_str());
  reader->Update();
  EXPECT_EQ(reader->GetErrorCode(), 0u) << file;
  vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
  return grid;
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool has_tmp_files(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".tmp") return true;
  }
  return false;
}

inline Frame frame_at(double strain) {
  Frame f = test_frame();
  f.strain = strain;
  f.time = 10.0 * strain;
  f.box.offset = std::fmod(strain * box_length, box_length);
  return f;
}

}  // namespace densa::vtk_test
