// The TOML configuration (README, "Configuration"): every key has a default
// (engine/parameters.hpp), unknown or ill-typed keys are InputErrors naming the key and the line.
// `--set section.key=value` overrides are parsed as TOML values (a bare word is taken as a string).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/parameters.hpp"

namespace densa::io {

// Parse a config file (path may be empty: defaults only) and apply the overrides in order.
engine::Parameters load_config(const std::string& path, const std::vector<std::string>& overrides);

// Parse config text (`origin` names it in messages).
engine::Parameters parse_config(const std::string& text, const std::string& origin,
                                const std::vector<std::string>& overrides);

// Well-formed UTF-8 (no overlong forms, surrogates or code points above U+10FFFF): every string
// of the config is written back as TOML and JSON.
bool is_valid_utf8(const std::string& s);

// Apply one "section.key=value" override.
void apply_override(engine::Parameters& p, const std::string& assignment);

// Set key "section.key" to `toml_value` (a TOML value's text, e.g. "0.56", "[1.0, 1.4]",
// "\"random\""); errors (unknown key, wrong type) are InputErrors that begin with `where`.
void apply_value(engine::Parameters& p, const std::string& key, const std::string& toml_value,
                 const std::string& where);

// The config as run, as nested JSON (section -> key -> value) and as TOML text.
nlohmann::json config_to_json(const engine::Parameters& p);
std::string config_to_toml(const engine::Parameters& p);

// FNV-1a of a byte string (config hashes, checkpoint checksums); fnv1a_update continues a hash
// over more bytes (fnv1a(s) == fnv1a_update(kFnv1aOffset, s.data(), s.size())).
inline constexpr std::uint64_t kFnv1aOffset = 1469598103934665603ULL;
std::uint64_t fnv1a_update(std::uint64_t h, const char* bytes, std::size_t n);
std::uint64_t fnv1a(const std::string& bytes);

// Hash of the keys that define the physics (everything but output.*, run.threads and
// shear.strain): a checkpoint is only resumed with the same physics. `leave_out` ("section.key")
// hashes as a version of densa without those keys did.
std::uint64_t physics_hash(const engine::Parameters& p,
                           const std::vector<std::string>& leave_out = {});

// All keys "section.key" with their default value rendered as TOML (for docs and --help).
std::vector<std::pair<std::string, std::string>> config_keys();

}  // namespace densa::io
