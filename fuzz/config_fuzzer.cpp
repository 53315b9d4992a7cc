// Fuzz target: the TOML config and its `--set` overrides (io/config.cpp), then the engine's
// parameter checks (Simulation::validate) and the config round trip a checkpoint relies on.
//
// Input: TOML text, optionally followed by a line "%%" and one `section.key=value` override
// per line (fuzz/corpus/config/ holds examples). Contract:
//   - parse_config / apply_override / validate throw densa::InputError or return;
//   - a config that validate() accepts survives config_to_toml -> parse_config with the same
//     physics_hash (a checkpoint embeds that text and refuses to resume otherwise).
// Anything else escaping, a crash or undefined behaviour is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"

namespace {

void split_input(const std::string& in, std::string& toml, std::vector<std::string>& overrides) {
  const std::string mark = "\n%%\n";
  const auto at = in.find(mark);
  toml = in.substr(0, at);
  if (at == std::string::npos) return;
  std::size_t from = at + mark.size();
  while (from <= in.size()) {
    const auto nl = in.find('\n', from);
    const std::string line = in.substr(from, nl == std::string::npos ? nl : nl - from);
    if (!line.empty()) overrides.push_back(line);
    if (nl == std::string::npos) break;
    from = nl + 1;
  }
}

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "config_fuzzer: %s: %s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string toml;
  std::vector<std::string> overrides;
  split_input(std::string(reinterpret_cast<const char*>(data), size), toml, overrides);
  densa::engine::Parameters p;
  try {
    p = densa::io::parse_config(toml, "fuzz.toml", overrides);
    densa::engine::Simulation::validate(p);
  } catch (const densa::InputError&) {
    return 0;  // a refused config is the expected outcome
  }
  // Accepted: it must round-trip through the text a checkpoint embeds.
  std::string text;
  try {
    text = densa::io::config_to_toml(p);
    const auto q = densa::io::parse_config(text, "round trip", {});
    if (densa::io::physics_hash(q) != densa::io::physics_hash(p))
      fail("physics_hash changed in the round trip", text);
  } catch (const std::exception& e) {
    fail("an accepted config does not round-trip", std::string(e.what()) + "\n" + text);
  }
  return 0;
}
