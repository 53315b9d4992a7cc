// box_NNNNNN.vtu: the sheared periodic cell as one hexahedron. Lees–Edwards: the image above
// (y + L) is displaced by +offset in x, so the face y = L is drawn shifted by +offset.
#include <vtkCellType.h>

#include "io/vtk_writer.hpp"
#include "io/vtu_common.hpp"

namespace densa::io {

void write_box_vtu(const Frame& frame, const std::filesystem::path& file) {
  const double l = frame.box.length;
  const double d = frame.box.offset;
  // VTK_HEXAHEDRON order: face z = 0 counter-clockwise (0..3), then face z = L (4..7).
  const std::vector<Vec3d> corners = {
      {0.0, 0.0, 0.0}, {l, 0.0, 0.0}, {l + d, l, 0.0}, {d, l, 0.0},
      {0.0, 0.0, l},   {l, 0.0, l},   {l + d, l, l},   {d, l, l},
  };
  auto grid = vtu::new_grid(frame);
  vtu::set_points(*grid, corners);
  vtu::set_uniform_cells(*grid, VTK_HEXAHEDRON, 8, 1);
  vtu::write_atomically(*grid, file);
}

}  // namespace densa::io
