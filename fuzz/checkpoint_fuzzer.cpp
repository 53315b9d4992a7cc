// Fuzz target: the checkpoint loader (io/checkpoint_read.cpp) and the first step of a resumed run.
//
// Input: one flag byte, then the file. If bit 0 of the flag is set, the harness repairs the
// header first (payload size, FNV-1a checksum and, when the embedded config parses, the physics
// hash; layout in io/checkpoint.hpp) so that mutations reach the payload decoder instead of
// stopping at the checksum. The seed corpus (fuzz/corpus/checkpoint/) holds real checkpoints of
// a tiny run with the flag set.
// Contract: read_checkpoint throws densa::InputError or returns a Simulation that can take a
// step (which may throw densa::PhysicsError for a state that blows up). Anything else
// escaping, a crash, a hang or undefined behaviour is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "engine/errors.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"

namespace {

constexpr std::size_t kHeader = 8 + 4 + 4 + 8 + 8 + 8;

std::uint64_t fnv1a(const char* s, std::size_t n) {
  std::uint64_t h = 1469598103934665603ULL;
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<unsigned char>(s[k]);
    h *= 1099511628211ULL;
  }
  return h;
}

void repair_header(std::string& file) {
  if (file.size() < kHeader) return;
  const char* payload = file.data() + kHeader;
  const std::uint64_t size = file.size() - kHeader;
  const std::uint64_t sum = fnv1a(payload, size);
  std::memcpy(file.data() + 24, &size, 8);
  std::memcpy(file.data() + 32, &sum, 8);
  std::uint64_t len = 0;
  if (size < 8) return;
  std::memcpy(&len, payload, 8);
  if (len > size - 8) return;
  try {
    const auto p = densa::io::parse_config(std::string(payload + 8, len), "embedded", {});
    std::uint32_t version = 0;
    std::memcpy(&version, file.data() + 8, 4);
    const std::uint64_t hash = densa::io::checkpoint_physics_hash(p, version);
    std::memcpy(file.data() + 16, &hash, 8);
  } catch (const densa::InputError&) {
  }
}

// The file each input is written to; removed when the fuzzer exits (left after a crash).
struct ScratchFile {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("densa_checkpoint_fuzz_" + std::to_string(::getpid()) + ".bin");
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

const std::filesystem::path& scratch_file() {
  static const ScratchFile f;
  return f.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  std::string file(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1) repair_header(file);
  {
    std::ofstream out(scratch_file(), std::ios::binary | std::ios::trunc);
    out.write(file.data(), static_cast<std::streamsize>(file.size()));
  }
  try {
    densa::io::LoadedCheckpoint ck = densa::io::read_checkpoint(scratch_file());
    ck.sim->step();  // what `densa resume` does next
  } catch (const densa::InputError&) {
  } catch (const densa::PhysicsError&) {
  }
  return 0;
}
