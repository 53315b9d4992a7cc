#include "io/vtu_reader.hpp"

#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>

#include "engine/errors.hpp"
#include "io/vtu_probe.hpp"
#include "io/vtu_screen.hpp"

namespace fs = std::filesystem;

namespace densa::io {
namespace {

// Collects VTK error events so a bad file becomes one InputError instead of stderr noise.
class ErrorCapture : public vtkCommand {
 public:
  static ErrorCapture* New() { return new ErrorCapture; }
  void Execute(vtkObject*, unsigned long, void* call_data) override {
    if (message.empty() && call_data) message = static_cast<const char*>(call_data);
    failed = true;
  }
  bool failed = false;
  std::string message;
};

void require_readable(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError("cannot read " + file.string() + ": no such file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot read " + file.string());
  // VTK's XML parser would report garbage on stderr before we could; catch the obvious case.
  char head[64] = {};
  in.read(head, sizeof head - 1);
  if (std::string(head).find('<') == std::string::npos) {
    throw InputError("cannot read " + file.string() + ": not a VTK XML file");
  }
  // VTK 9.1 trusts the declared array types and sizes (a damaged file can make it crash or
  // allocate terabytes; io/vtu_screen.hpp): screen the whole file first.
  in.clear();
  in.seekg(0);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  screen_vtu(text, file.string());
}

// Runs `reader` on `file` with its errors going to `errors` instead of stderr.
void parse(vtkXMLUnstructuredGridReader* reader, ErrorCapture* errors, const fs::path& file) {
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->SetFileName(file.c_str());
  reader->Update();
}

}  // namespace

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const fs::path& file) {
  require_readable(file);
  std::error_code ec;
  const auto limit = vtu_probe_limit(fs::file_size(file, ec));
  switch (probe_vtu(file, limit)) {
    case VtuProbe::parses:
      break;
    case VtuProbe::crashes:
      throw InputError(
          "cannot read " + file.string() +
          ": VTK's reader crashes on it (damaged or not written by densa or ParaView)");
    case VtuProbe::too_slow:
      throw InputError(
          fmt::format("cannot read {}: VTK's reader takes more than {:.1f} s on it "
                      "(damaged or not written by densa or ParaView)",
                      file.string(), std::chrono::duration<double>(limit).count()));
  }
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  vtkNew<ErrorCapture> errors;
  parse(reader, errors, file);
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (errors->failed || !grid) {
    std::string why = errors->message;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw InputError("cannot read " + file.string() + " as a VTK unstructured grid" +
                     (why.empty() ? std::string() : ": " + why));
  }
  return vtkSmartPointer<vtkUnstructuredGrid>(grid);
}

std::optional<double> field_value(vtkUnstructuredGrid& grid, const char* name) {
  vtkFieldData* fd = grid.GetFieldData();
  vtkDataArray* a = fd ? fd->GetArray(name) : nullptr;
  if (!a || a->GetNumberOfTuples() < 1) return std::nullopt;
  return a->GetComponent(0, 0);
}

}  // namespace densa::io
