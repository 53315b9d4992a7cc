// The key table of the TOML configuration (io/config.hpp): every key's section, name, kind and
// the field of engine::Parameters it sets. It is the one list of keys: the TOML and `--set`
// parsing, the unknown-key errors, config.toml, the config in summary.json and the physics hash
// all go through it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "engine/parameters.hpp"

namespace densa::io::config_table {

enum class Kind { integer, real, boolean, string, pair };

struct Key {
  const char* section;
  const char* name;
  Kind kind;
  // int64_t*, double*, bool*, std::string* or PairRef*
  std::function<void*(engine::Parameters&)> field;
};

// `system.radii` and `system.fractions` are two-element arrays backed by two fields each.
struct PairRef {
  double* a;
  double* b;
};

// Every key; config.toml lists a section's keys in this order.
const std::vector<Key>& keys();

// The key `section.name`, or nullptr.
const Key* find_key(const std::string& section, const std::string& name);

// What a value of kind `k` must be, for error messages ("an integer", "a number", ...).
const char* kind_name(Kind k);

}  // namespace densa::io::config_table
