// Shared pieces of the three .vtu writers (particles, contacts, box): the field data every
// file carries, typed array helpers, uniform cell blocks and the atomic tmp + rename write.
// Internal to io/; the public entry points are in io/vtk_writer.hpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include "io/frames.hpp"

class vtkDataSetAttributes;

namespace densa::io::vtu {

// An empty grid whose field data holds TimeValue (= strain, ParaView's time), Time, Strain,
// BoxLength and BoxOffset, each a one-tuple double array.
vtkSmartPointer<vtkUnstructuredGrid> new_grid(const Frame& frame);

// Points as doubles, copied from a contiguous array of xyz triples.
void set_points(vtkUnstructuredGrid& grid, const std::vector<Vec3d>& points);

// `cell_count` cells of one VTK type, each over `points_per_cell` consecutive points:
// cell c uses points c*k ... c*k+k-1.
void set_uniform_cells(vtkUnstructuredGrid& grid, int vtk_cell_type, std::int64_t points_per_cell,
                       std::int64_t cell_count);

// Named arrays: Float64 (1 or 3 components), Int32, Int64, matching the element type.
void add_array(vtkDataSetAttributes& data, const char* name, const std::vector<double>& values);
void add_array(vtkDataSetAttributes& data, const char* name, const std::vector<Vec3d>& values);
void add_array(vtkDataSetAttributes& data, const char* name,
               const std::vector<std::int32_t>& values);
void add_array(vtkDataSetAttributes& data, const char* name,
               const std::vector<std::int64_t>& values);

// Writes `grid` as appended, zlib-compressed binary with UInt64 headers to `file`.tmp and
// renames it to `file`, so a killed run never leaves a half-written file under the final
// name. Throws std::runtime_error naming the file on failure.
void write_atomically(vtkUnstructuredGrid& grid, const std::filesystem::path& file);

// `file` with ".tmp" appended to the full name (particles_000001.vtu.tmp).
std::filesystem::path tmp_path(const std::filesystem::path& file);

// Throws std::invalid_argument unless `size` == `expected`; `what` names the array.
void check_size(std::size_t size, std::size_t expected, const std::string& what);

}  // namespace densa::io::vtu
