#include "io/vtu_common.hpp"

#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include <vtkCellArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkPoints.h>
#include <vtkTypeInt64Array.h>
#include <vtkXMLUnstructuredGridWriter.h>

namespace densa::io::vtu {

namespace {

static_assert(sizeof(Vec3d) == 3 * sizeof(double), "Vec3d must be three packed doubles");
static_assert(sizeof(vtkTypeInt64) == sizeof(std::int64_t));
static_assert(sizeof(int) == sizeof(std::int32_t));

// zlib level 1..9. Level 1 writes ~25% faster than VTK's default 5 for files under 1% larger
// (float data barely compresses; bench/vtk_write_bench.cpp).
constexpr int compression_level = 1;

void add_scalar_field(vtkFieldData& fields, const char* name, double value) {
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(1);
  array->SetValue(0, value);
  fields.AddArray(array);
}

// A new array of `components` x `tuples` elements copied from `source`.
template <class ArrayType>
void add_copied(vtkDataSetAttributes& data, const char* name, int components, std::size_t tuples,
                const void* source) {
  auto array = vtkSmartPointer<ArrayType>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
  if (tuples > 0) {
    std::memcpy(array->GetPointer(0), source,
                tuples * static_cast<std::size_t>(components) * sizeof(*array->GetPointer(0)));
  }
  data.AddArray(array);
}

std::string describe_error(unsigned long code) {
  switch (code) {
    case vtkErrorCode::CannotOpenFileError:
      return "cannot open the file";
    case vtkErrorCode::OutOfDiskSpaceError:
      return "out of disk space";
    default:
      return "VTK error code " + std::to_string(code);
  }
}

}  // namespace

vtkSmartPointer<vtkUnstructuredGrid> new_grid(const Frame& frame) {
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkFieldData& fields = *grid->GetFieldData();
  add_scalar_field(fields, "TimeValue", frame.strain);
  add_scalar_field(fields, "Time", frame.time);
  add_scalar_field(fields, "Strain", frame.strain);
  add_scalar_field(fields, "BoxLength", frame.box.length);
  add_scalar_field(fields, "BoxOffset", frame.box.offset);
  return grid;
}

void set_points(vtkUnstructuredGrid& grid, const std::vector<Vec3d>& points) {
  auto coordinates = vtkSmartPointer<vtkDoubleArray>::New();
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(static_cast<vtkIdType>(points.size()));
  if (!points.empty()) {
    std::memcpy(coordinates->GetPointer(0), points.data(), points.size() * sizeof(Vec3d));
  }
  auto vtk_points = vtkSmartPointer<vtkPoints>::New();
  vtk_points->SetData(coordinates);
  grid.SetPoints(vtk_points);
}

void set_uniform_cells(vtkUnstructuredGrid& grid, int vtk_cell_type, std::int64_t points_per_cell,
                       std::int64_t cell_count) {
  auto offsets = vtkSmartPointer<vtkIdTypeArray>::New();
  auto connectivity = vtkSmartPointer<vtkIdTypeArray>::New();
  offsets->SetNumberOfTuples(static_cast<vtkIdType>(cell_count + 1));
  connectivity->SetNumberOfTuples(static_cast<vtkIdType>(cell_count * points_per_cell));
  vtkIdType* off = offsets->GetPointer(0);
  vtkIdType* conn = connectivity->GetPointer(0);
  const auto k = static_cast<vtkIdType>(points_per_cell);
  for (vtkIdType c = 0; c <= static_cast<vtkIdType>(cell_count); ++c) off[c] = c * k;
  for (vtkIdType p = 0; p < static_cast<vtkIdType>(cell_count) * k; ++p) conn[p] = p;
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, connectivity);
  grid.SetCells(vtk_cell_type, cells);
}

void add_array(vtkDataSetAttributes& data, const char* name, const std::vector<double>& values) {
  add_copied<vtkDoubleArray>(data, name, 1, values.size(), values.data());
}

void add_array(vtkDataSetAttributes& data, const char* name, const std::vector<Vec3d>& values) {
  add_copied<vtkDoubleArray>(data, name, 3, values.size(), values.data());
}

void add_array(vtkDataSetAttributes& data, const char* name,
               const std::vector<std::int32_t>& values) {
  add_copied<vtkIntArray>(data, name, 1, values.size(), values.data());
}

void add_array(vtkDataSetAttributes& data, const char* name,
               const std::vector<std::int64_t>& values) {
  add_copied<vtkTypeInt64Array>(data, name, 1, values.size(), values.data());
}

std::filesystem::path tmp_path(const std::filesystem::path& file) {
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  return tmp;
}

void write_atomically(vtkUnstructuredGrid& grid, const std::filesystem::path& file) {
  const std::filesystem::path tmp = tmp_path(file);
  auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(&grid);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();  // raw binary after the XML header: smaller and faster
  writer->SetCompressorTypeToZLib();
  writer->SetCompressionLevel(compression_level);
  writer->SetHeaderTypeToUInt64();
  const int ok = writer->Write();
  std::error_code ec;
  if (ok != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + file.string() + ": " +
                             describe_error(writer->GetErrorCode()));
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    const std::string reason = ec.message();
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " +
                             reason);
  }
}

void check_size(std::size_t size, std::size_t expected, const std::string& what) {
  if (size != expected) {
    throw std::invalid_argument(what + " has " + std::to_string(size) + " entries, expected " +
                                std::to_string(expected));
  }
}

}  // namespace densa::io::vtu
