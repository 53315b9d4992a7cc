// contacts_NNNNNN.vtu: one line cell per drawable segment (io::contact_segments), each with its
// own two points, and the pair's data as cell data. A pair across a periodic or Lees–Edwards
// boundary is two half-segments carrying the same values.
#include <cmath>

#include <vtkCellData.h>
#include <vtkCellType.h>

#include "io/contact_segments.hpp"
#include "io/vtk_writer.hpp"
#include "io/vtu_common.hpp"

namespace densa::io {

namespace {

// values[segment.contact] for each segment.
template <class T>
std::vector<T> per_segment(const std::vector<T>& values, const std::vector<Segment>& segments) {
  std::vector<T> out(segments.size());
  for (std::size_t s = 0; s < segments.size(); ++s) out[s] = values[segments[s].contact];
  return out;
}

}  // namespace

void write_contacts_vtu(const Frame& frame, const std::filesystem::path& file,
                        bool include_lubrication_pairs) {
  const ContactFrame& c = frame.contacts;
  const std::size_t n = c.size();
  vtu::check_size(c.position_j.size(), n, "contacts.position_j");
  vtu::check_size(c.separation.size(), n, "contacts.separation");
  vtu::check_size(c.force.size(), n, "contacts.force");
  vtu::check_size(c.fn.size(), n, "contacts.fn");
  vtu::check_size(c.ft.size(), n, "contacts.ft");
  vtu::check_size(c.overlap.size(), n, "contacts.overlap");
  vtu::check_size(c.sliding.size(), n, "contacts.sliding");
  vtu::check_size(c.lubrication_only.size(), n, "contacts.lubrication_only");
  vtu::check_size(c.i.size(), n, "contacts.i");
  vtu::check_size(c.j.size(), n, "contacts.j");

  const std::vector<Segment> segments = contact_segments(c, include_lubrication_pairs);
  const std::size_t m = segments.size();

  std::vector<Vec3d> points(2 * m);
  std::vector<double> force_magnitude(m);
  for (std::size_t s = 0; s < m; ++s) {
    points[2 * s] = segments[s].from;
    points[2 * s + 1] = segments[s].to;
    const Vec3d& f = c.force[segments[s].contact];
    force_magnitude[s] = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  }

  auto grid = vtu::new_grid(frame);
  vtu::set_points(*grid, points);
  vtu::set_uniform_cells(*grid, VTK_LINE, 2, static_cast<std::int64_t>(m));

  vtkCellData& data = *grid->GetCellData();
  vtu::add_array(data, "force", per_segment(c.force, segments));
  vtu::add_array(data, "force_magnitude", force_magnitude);
  vtu::add_array(data, "fn", per_segment(c.fn, segments));
  vtu::add_array(data, "ft", per_segment(c.ft, segments));
  vtu::add_array(data, "overlap", per_segment(c.overlap, segments));
  vtu::add_array(data, "sliding", per_segment(c.sliding, segments));
  vtu::add_array(data, "lubrication_only", per_segment(c.lubrication_only, segments));
  vtu::add_array(data, "i", per_segment(c.i, segments));
  vtu::add_array(data, "j", per_segment(c.j, segments));
  vtu::write_atomically(*grid, file);
}

}  // namespace densa::io
