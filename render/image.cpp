#include "render/image.hpp"

#include <filesystem>
#include <stdexcept>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

namespace densa::render {

RgbImage read_png(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error("cannot read " + path + ": no such file");
  }
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(path.c_str()))
    throw std::runtime_error("cannot read " + path + ": not a PNG");
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  auto* scalars = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  if (!scalars) throw std::runtime_error("cannot read " + path + ": not an 8-bit PNG");
  const int components = scalars->GetNumberOfComponents();
  if (components < 3) throw std::runtime_error("cannot read " + path + ": not an RGB PNG");

  int dims[3];
  image->GetDimensions(dims);
  RgbImage out;
  out.width = dims[0];
  out.height = dims[1];
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3);
  const unsigned char* src = scalars->GetPointer(0);
  for (int y = 0; y < out.height; ++y) {
    const int src_row = out.height - 1 - y;  // VTK images start at the bottom row
    for (int x = 0; x < out.width; ++x) {
      const std::size_t s =
          (static_cast<std::size_t>(src_row) * static_cast<std::size_t>(out.width) +
           static_cast<std::size_t>(x)) *
          static_cast<std::size_t>(components);
      const std::size_t d = (static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) +
                             static_cast<std::size_t>(x)) *
                            3;
      out.rgb[d] = src[s];
      out.rgb[d + 1] = src[s + 1];
      out.rgb[d + 2] = src[s + 2];
    }
  }
  return out;
}

}  // namespace densa::render
