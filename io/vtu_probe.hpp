// Parsing a .vtu in a throw-away child process before densa parses it (docs/reliability.md).
// VTK 9.1's XML reader trusts the file: the fuzzers keep finding inputs that pass every check of
// io/vtu_screen and still crash it (null dereferences, std::terminate from inside the parser) or
// keep it busy for many seconds (allocating and clearing what a damaged header declares).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>

namespace densa::io {

enum class VtuProbe { parses, crashes, too_slow };

// Parses `file` with vtkXMLUnstructuredGridReader in a forked child whose output goes to
// /dev/null. `parses` if the child ends normally (a file VTK reports errors on also "parses":
// the caller's own parse reports them); `crashes` if it dies by a signal, aborts or throws;
// `too_slow` if it runs longer than `limit` (it is then killed). Without fork(): `parses`.
VtuProbe probe_vtu(const std::filesystem::path& file, std::chrono::milliseconds limit);

// How long the probe gives VTK on a file of `bytes`: 1 s plus 1 s per MB. VTK reads densa's
// files at tens of MB/s, so a good file is never near it, while a small damaged one that makes
// VTK allocate and clear hundreds of MB is refused in about a second.
std::chrono::milliseconds vtu_probe_limit(std::uintmax_t bytes);

}  // namespace densa::io
