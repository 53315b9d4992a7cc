#include "io/run_directory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "engine/errors.hpp"

namespace densa::io {

namespace fs = std::filesystem;

namespace {

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A name `densa run` writes in the run directory itself.
bool is_output_name(std::string name) {
  if (ends_with(name, ".tmp")) name.resize(name.size() - 4);
  for (const char* fixed : {"thermo.csv", "summary.json", "log.txt", "config.toml",
                            "checkpoint.bin", "checkpoint.prev.bin", "checkpoint_failed.bin",
                            "failure.txt", "particles.pvd", "contacts.pvd", "box.pvd"})
    if (name == fixed) return true;
  if (starts_with(name, "velocity_correlation") && ends_with(name, ".csv")) return true;
  for (const char* series : {"particles_", "contacts_", "box_"})
    if (starts_with(name, series) && ends_with(name, ".vtu")) return true;
  return false;
}

}  // namespace

std::vector<fs::path> run_outputs(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (!e.is_directory(ec) && is_output_name(e.path().filename().string()))
      out.push_back(e.path());
  for (const auto& e : fs::directory_iterator(dir / "render", ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory(ec) && starts_with(name, "chains_") &&
        (ends_with(name, ".png") || ends_with(name, ".png.tmp")))
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool holds_run(const fs::path& dir) {
  const auto files = run_outputs(dir);
  return std::any_of(files.begin(), files.end(),
                     [](const fs::path& f) { return f.filename() != "config.toml"; });
}

void remove_run_outputs(const fs::path& dir) {
  for (const auto& f : run_outputs(dir)) {
    std::error_code ec;
    fs::remove(f, ec);
    if (ec)
      throw InputError(
          fmt::format("--overwrite: cannot remove '{}': {}", f.string(), ec.message()));
  }
  std::error_code ec;
  if (fs::is_directory(dir / "render", ec) && fs::is_empty(dir / "render", ec))
    fs::remove(dir / "render", ec);
}

}  // namespace densa::io
