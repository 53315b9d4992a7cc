// Fuzz target: the .pvd collection parser (io/pvd_collection.cpp) that `densa render X.pvd`
// and `densa resume` read. Contract: parse_pvd returns entries or throws densa::InputError;
// the entries it returns survive format_pvd -> parse_pvd (same count, files and timesteps to
// the 12 printed digits). Anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/errors.hpp"
#include "io/pvd_collection.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<densa::io::PvdEntry> entries;
  try {
    entries = densa::io::parse_pvd(text, "fuzz.pvd");
  } catch (const densa::InputError&) {
    return 0;
  }
  const std::string again = densa::io::format_pvd(entries);
  std::vector<densa::io::PvdEntry> back;
  try {
    back = densa::io::parse_pvd(again, "round trip");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pvd_fuzzer: format_pvd output does not parse: %s\n%s\n", e.what(),
                 again.c_str());
    std::abort();
  }
  if (back.size() != entries.size()) {
    std::fprintf(stderr, "pvd_fuzzer: round trip changed the entry count\n%s\n", again.c_str());
    std::abort();
  }
  for (std::size_t k = 0; k < back.size(); ++k) {
    const double a = entries[k].timestep, b = back[k].timestep;
    const bool same = (std::isnan(a) && std::isnan(b)) || a == b ||
                      std::abs(a - b) <= 1e-11 * std::max(std::abs(a), std::abs(b));
    if (back[k].file != entries[k].file || !same) {
      std::fprintf(stderr, "pvd_fuzzer: round trip changed entry %zu\n%s\n", k, again.c_str());
      std::abort();
    }
  }
  return 0;
}
