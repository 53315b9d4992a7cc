// Fuzz target: the .vtu reader `densa render` uses: render::load_scene, through io::read_vtu
// (io::screen_vtu, then VTK's vtkXMLUnstructuredGridReader). The input is written as
// contacts_000000.vtu and, the same bytes, as its particles_000000.vtu and box_000000.vtu
// siblings, so one input exercises the contacts, spheres and box paths. Contract: load_scene
// returns a scene or throws densa::InputError; anything else escaping, a crash or undefined
// behaviour is a bug. VTK itself is not instrumented (Debian's build): coverage guidance comes
// from our code only, and ASan sees VTK's heap allocations but not its other accesses.
#include <unistd.h>
#include <vtkOutputWindow.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/errors.hpp"
#include "render/load_scene.hpp"

namespace fs = std::filesystem;

namespace {

// The directory each input is written to; removed when the fuzzer exits (left after a crash).
struct ScratchDir {
  fs::path path = fs::temp_directory_path() / ("densa_vtu_fuzz_" + std::to_string(::getpid()));
  ScratchDir() { fs::create_directories(path); }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

const fs::path& scratch_dir() {
  static const ScratchDir d;
  return d.path;
}

void write(const fs::path& f, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(f, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // VTK reports parse errors through observers (which load_scene turns into InputError) and
  // also prints them; keep the fuzzer's output readable.
  vtkOutputWindow::GetInstance()->SetDisplayMode(vtkOutputWindow::NEVER);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path contacts = scratch_dir() / "contacts_000000.vtu";
  write(contacts, data, size);
  write(scratch_dir() / "particles_000000.vtu", data, size);
  write(scratch_dir() / "box_000000.vtu", data, size);
  try {
    const auto scene = densa::render::load_scene(contacts);
    (void)scene;
  } catch (const densa::InputError&) {
  }
  return 0;
}
