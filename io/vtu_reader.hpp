// Reading densa's .vtu output back (densa render, densa analyze): one guarded entry point, so a
// damaged or foreign file becomes an InputError naming it instead of VTK's stderr noise.
#pragma once

#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <filesystem>
#include <optional>

namespace densa::io {

// Throws densa::InputError naming the file if it is missing, not VTK XML, or unreadable. The
// file is screened (io/vtu_screen.hpp) and then parsed once in a forked probe process first
// (io/vtu_probe.hpp), so that an input on which VTK 9.1's reader crashes is refused instead of
// taking densa down, and one it takes too long on (io::vtu_probe_limit) is refused in seconds.
vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::filesystem::path& file);

// The first value of a field-data array (TimeValue, BoxLength, BoxOffset...), if present.
std::optional<double> field_value(vtkUnstructuredGrid& grid, const char* name);

}  // namespace densa::io
