// particles_NNNNNN.vtu: one vertex per particle with its state as point data.
#include <vtkCellType.h>
#include <vtkPointData.h>

#include "io/vtk_writer.hpp"
#include "io/vtu_common.hpp"

namespace densa::io {

void write_particles_vtu(const Frame& frame, const std::filesystem::path& file) {
  const ParticleFrame& p = frame.particles;
  const std::size_t n = p.size();
  vtu::check_size(p.velocity.size(), n, "particles.velocity");
  vtu::check_size(p.nonaffine_velocity.size(), n, "particles.nonaffine_velocity");
  vtu::check_size(p.unwrapped.size(), n, "particles.unwrapped");
  vtu::check_size(p.nonaffine_displacement.size(), n, "particles.nonaffine_displacement");
  vtu::check_size(p.omega.size(), n, "particles.omega");
  vtu::check_size(p.force.size(), n, "particles.force");
  vtu::check_size(p.torque.size(), n, "particles.torque");
  vtu::check_size(p.active_direction.size(), n, "particles.active_direction");
  vtu::check_size(p.radius.size(), n, "particles.radius");
  vtu::check_size(p.id.size(), n, "particles.id");
  vtu::check_size(p.type.size(), n, "particles.type");
  vtu::check_size(p.active.size(), n, "particles.active");
  vtu::check_size(p.coordination.size(), n, "particles.coordination");

  auto grid = vtu::new_grid(frame);
  vtu::set_points(*grid, p.position);
  vtu::set_uniform_cells(*grid, VTK_VERTEX, 1, static_cast<std::int64_t>(n));

  std::vector<double> diameter(n);
  for (std::size_t k = 0; k < n; ++k) diameter[k] = 2.0 * p.radius[k];

  vtkPointData& data = *grid->GetPointData();
  vtu::add_array(data, "id", p.id);
  vtu::add_array(data, "type", p.type);
  vtu::add_array(data, "radius", p.radius);
  vtu::add_array(data, "diameter", diameter);
  vtu::add_array(data, "velocity", p.velocity);
  vtu::add_array(data, "nonaffine_velocity", p.nonaffine_velocity);
  vtu::add_array(data, "unwrapped", p.unwrapped);
  vtu::add_array(data, "nonaffine_displacement", p.nonaffine_displacement);
  vtu::add_array(data, "omega", p.omega);
  vtu::add_array(data, "force", p.force);
  vtu::add_array(data, "torque", p.torque);
  vtu::add_array(data, "active_direction", p.active_direction);
  vtu::add_array(data, "active", p.active);
  vtu::add_array(data, "coordination", p.coordination);
  vtu::write_atomically(*grid, file);
}

}  // namespace densa::io
