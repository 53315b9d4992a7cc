#include "io/config.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"
#include "io/config_key_table.hpp"

namespace densa::io {

using engine::Parameters;
using namespace config_table;

namespace {

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

std::string where(const std::string& origin, const toml::source_region& src) {
  if (src.begin.line == 0) return origin;
  return fmt::format("{} line {}", origin, src.begin.line);
}

std::optional<double> as_number(const toml::node& n) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
  return std::nullopt;
}

// Store `node` into key `k` of `p`, or throw naming the key.
void assign(Parameters& p, const Key& k, const toml::node& node, const std::string& at) {
  const std::string full = fmt::format("{}.{}", k.section, k.name);
  auto bad = [&]() {
    return InputError(fmt::format("{}: key '{}' must be {} (got {})", at, full, kind_name(k.kind),
                                  type_name(node)));
  };
  switch (k.kind) {
    case Kind::integer: {
      auto v = node.value_exact<std::int64_t>();
      if (!v) throw bad();
      *static_cast<std::int64_t*>(k.field(p)) = *v;
      break;
    }
    case Kind::real: {
      auto v = as_number(node);
      if (!v) throw bad();
      *static_cast<double*>(k.field(p)) = *v;
      break;
    }
    case Kind::boolean: {
      auto v = node.value_exact<bool>();
      if (!v) throw bad();
      *static_cast<bool*>(k.field(p)) = *v;
      break;
    }
    case Kind::string: {
      auto v = node.value_exact<std::string>();
      if (!v) throw bad();
      *static_cast<std::string*>(k.field(p)) = *v;
      break;
    }
    case Kind::pair: {
      const toml::array* arr = node.as_array();
      if (!arr || arr->size() != 2) throw bad();
      auto a = as_number(*arr->get(0)), b = as_number(*arr->get(1));
      if (!a || !b) throw bad();
      if (full == "system.fractions") {
        // Number fractions of the small and the large spheres: they must add up to 1 (to
        // rounding: 1e-9), not be rescaled behind the user's back.
        if (!(*a >= 0.0 && *b >= 0.0) || !(std::abs(*a + *b - 1.0) <= 1e-9))
          throw InputError(fmt::format(
              "{}: key 'system.fractions' must be two non-negative number fractions (small, "
              "large) that sum to 1 (got [{}, {}], sum {})",
              at, *a, *b, *a + *b));
        p.system.fraction_small = *a / (*a + *b);
      } else {
        auto* r = static_cast<PairRef*>(k.field(p));
        *r->a = *a;
        *r->b = *b;
      }
      break;
    }
  }
}

void apply_table(Parameters& p, const toml::table& root, const std::string& origin) {
  for (const auto& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    const toml::table* table = section_node.as_table();
    if (!table) {
      throw InputError(
          fmt::format("{}: '{}' is not a section; keys live in sections such as "
                      "[system] or [shear]",
                      where(origin, section_node.source()), section));
    }
    bool known_section = false;
    for (const auto& k : keys()) known_section = known_section || section == k.section;
    if (!known_section)
      throw InputError(
          fmt::format("{}: unknown section [{}]", where(origin, section_node.source()), section));
    for (const auto& [key, node] : *table) {
      const std::string name(key.str());
      const Key* k = find_key(section, name);
      if (!k)
        throw InputError(
            fmt::format("{}: unknown key '{}.{}'", where(origin, node.source()), section, name));
      assign(p, *k, node, where(origin, node.source()));
    }
  }
}

}  // namespace

// Well-formed UTF-8 (no overlong forms, surrogates or code points above U+10FFFF).
bool is_valid_utf8(const std::string& s) {
  for (std::size_t k = 0; k < s.size();) {
    const auto c = static_cast<unsigned char>(s[k]);
    std::size_t len = 0;
    if (c < 0x80)
      len = 1;
    else if (c >= 0xC2 && c <= 0xDF)
      len = 2;
    else if (c >= 0xE0 && c <= 0xEF)
      len = 3;
    else if (c >= 0xF0 && c <= 0xF4)
      len = 4;
    if (len == 0 || len > s.size() - k) return false;
    for (std::size_t m = 1; m < len; ++m)
      if ((static_cast<unsigned char>(s[k + m]) & 0xC0) != 0x80) return false;
    const auto d = len > 1 ? static_cast<unsigned char>(s[k + 1]) : 0;
    if ((c == 0xE0 && d < 0xA0) || (c == 0xED && d >= 0xA0) || (c == 0xF0 && d < 0x90) ||
        (c == 0xF4 && d >= 0x90))
      return false;
    k += len;
  }
  return true;
}

void apply_override(Parameters& p, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw InputError(fmt::format("--set '{}': expected section.key=value", assignment));
  const std::string section = assignment.substr(0, dot);
  const std::string name = assignment.substr(dot + 1, eq - dot - 1);
  const std::string value = assignment.substr(eq + 1);
  const Key* k = find_key(section, name);
  if (!k) throw InputError(fmt::format("--set: unknown key '{}.{}'", section, name));
  toml::table t;
  try {
    t = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    // A bare word (e.g. --set active.phase=synchronous) is a string; like one in a file it
    // must be UTF-8 (the config is written back as TOML and JSON).
    if (!is_valid_utf8(value))
      throw InputError(
          fmt::format("--set {}.{}: the value is not valid UTF-8 text", section, name));
    t = toml::table{{"v", value}};
  }
  assign(p, *k, *t.get("v"), fmt::format("--set {}.{}", section, name));
}

void apply_value(Parameters& p, const std::string& key, const std::string& toml_value,
                 const std::string& where) {
  const auto dot = key.find('.');
  const Key* k =
      dot == std::string::npos ? nullptr : find_key(key.substr(0, dot), key.substr(dot + 1));
  if (!k) throw InputError(fmt::format("{}: unknown key '{}'", where, key));
  toml::table t;
  try {
    t = toml::parse("v = " + toml_value);
  } catch (const toml::parse_error&) {
    throw InputError(fmt::format("{}: key '{}': '{}' is not a TOML value", where, key, toml_value));
  }
  assign(p, *k, *t.get("v"), where);
}

Parameters parse_config(const std::string& text, const std::string& origin,
                        const std::vector<std::string>& overrides) {
  Parameters p;
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{} line {}, column {}: {}", origin, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  apply_table(p, root, origin);
  for (const auto& o : overrides) apply_override(p, o);
  return p;
}

Parameters load_config(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return parse_config("", "(defaults)", overrides);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format(
        "config file '{}' is a directory (a run directory is continued with `densa resume {}`)",
        path, path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read config file '{}'", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), path, overrides);
}

nlohmann::json config_to_json(const Parameters& p_in) {
  Parameters p = p_in;
  nlohmann::json j = nlohmann::json::object();
  for (const auto& k : keys()) {
    auto& slot = j[k.section][k.name];
    switch (k.kind) {
      case Kind::integer:
        slot = *static_cast<std::int64_t*>(k.field(p));
        break;
      case Kind::real:
        slot = *static_cast<double*>(k.field(p));
        break;
      case Kind::boolean:
        slot = *static_cast<bool*>(k.field(p));
        break;
      case Kind::string:
        slot = *static_cast<std::string*>(k.field(p));
        break;
      case Kind::pair: {
        auto* r = static_cast<PairRef*>(k.field(p));
        slot = nlohmann::json::array({*r->a, *r->b});
        break;
      }
    }
  }
  return j;
}

std::string config_to_toml(const Parameters& p) {
  const nlohmann::json j = config_to_json(p);
  // The sections in the order of the key table (io/config_key_table.cpp), each once.
  std::vector<std::string> sections;
  for (const auto& k : keys())
    if (std::find(sections.begin(), sections.end(), k.section) == sections.end())
      sections.emplace_back(k.section);
  std::string out;
  for (const std::string& section : sections) {
    out += fmt::format("[{}]\n", section);
    for (const auto& k : keys()) {
      if (k.section != section) continue;
      const auto& v = j[section][k.name];
      std::string s;
      if (v.is_array()) {
        s = fmt::format("[{:.17g}, {:.17g}]", v[0].get<double>(), v[1].get<double>());
      } else if (v.is_number_float()) {
        s = fmt::format("{:.17g}", v.get<double>());
        if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      } else if (v.is_string()) {
        std::ostringstream quoted;  // TOML's escapes, not JSON's (which leave DEL raw)
        quoted << toml::value<std::string>(v.get<std::string>());
        s = quoted.str();
      } else {
        s = v.dump();
      }
      out += fmt::format("{} = {}\n", k.name, s);
    }
    out += "\n";
  }
  return out;
}

std::uint64_t physics_hash(const Parameters& p, const std::vector<std::string>& leave_out) {
  nlohmann::json j = config_to_json(p);
  j.erase("output");
  j["run"].erase("threads");
  j["run"].erase("prefetch");
  j["shear"].erase("strain");
  j["analysis"].erase("steady_start");
  for (const std::string& key : leave_out) {
    const auto dot = key.find('.');
    const std::string section = key.substr(0, dot);
    j[section].erase(key.substr(dot + 1));
    if (j[section].empty()) j.erase(section);  // a section that version did not have at all
  }
  return fnv1a(j.dump());
}

std::uint64_t fnv1a_update(std::uint64_t h, const char* bytes, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<unsigned char>(bytes[k]);
    h *= 1099511628211ULL;
  }
  return h;
}

std::uint64_t fnv1a(const std::string& bytes) {
  return fnv1a_update(kFnv1aOffset, bytes.data(), bytes.size());
}

std::vector<std::pair<std::string, std::string>> config_keys() {
  const nlohmann::json j = config_to_json(Parameters{});
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& k : keys())
    out.emplace_back(fmt::format("{}.{}", k.section, k.name), j[k.section][k.name].dump());
  return out;
}

}  // namespace densa::io
