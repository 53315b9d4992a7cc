#include "app/sweep_toml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/sweep_run_name.hpp"
#include "engine/errors.hpp"
#include "engine/parameters.hpp"
#include "io/config.hpp"

namespace densa::app::sweep_file {

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string at(const std::string& file, const toml::node& n) {
  return line_of(n) > 0 ? fmt::format("{} line {}", file, line_of(n)) : file;
}

namespace {

const nlohmann::json& defaults() {
  static const nlohmann::json j = io::config_to_json(engine::Parameters{});
  return j;
}

}  // namespace

const nlohmann::json* default_of(const std::string& key) {
  const auto dot = key.find('.');
  if (dot == std::string::npos) return nullptr;
  const auto s = defaults().find(key.substr(0, dot));
  if (s == defaults().end()) return nullptr;
  const auto k = s->find(key.substr(dot + 1));
  return k == s->end() ? nullptr : &*k;
}

bool before(const toml::node* a, const toml::node* b) {
  const auto& x = a->source().begin;
  const auto& y = b->source().begin;
  return x.line != y.line ? x.line < y.line : x.column < y.column;
}

std::vector<Entry> entries(const toml::table& t, const std::string& file,
                           const std::string& table_name,
                           const std::vector<std::string>& extra_keys) {
  std::vector<Entry> out;
  for (const auto& [k, v] : t) {
    const std::string name(k.str());
    if (std::find(extra_keys.begin(), extra_keys.end(), name) != extra_keys.end()) continue;
    if (name.find('.') == std::string::npos && v.is_table() && !v.as_table()->contains("from")) {
      for (const auto& [k2, v2] : *v.as_table())
        out.push_back({name + "." + std::string(k2.str()), &v2});
    } else {
      out.push_back({name, &v});
    }
  }
  for (const auto& e : out) {
    if (!default_of(e.key))
      throw InputError(fmt::format("{}: unknown key '{}' in [{}] (not a config key)",
                                   at(file, *e.node), e.key, table_name));
    if (e.key == "output.dir")
      throw InputError(fmt::format(
          "{}: 'output.dir' cannot be set in a sweep: each run's directory is named after its "
          "values inside the sweep directory (--out)",
          at(file, *e.node)));
  }
  std::sort(out.begin(), out.end(),
            [](const Entry& a, const Entry& b) { return before(a.node, b.node); });
  return out;
}

std::string float_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{:.17g}", v);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string toml_text(const toml::node& n, const std::string& where) {
  if (auto i = n.value_exact<std::int64_t>()) return fmt::format("{}", *i);
  if (auto d = n.value_exact<double>()) return float_text(*d);
  if (auto b = n.value_exact<bool>()) return *b ? "true" : "false";
  if (n.is_string()) {
    std::ostringstream s;
    s << *n.as_string();
    return s.str();
  }
  if (const toml::array* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) s += ", ";
      s += toml_text(*a->get(k), where);
    }
    return s + "]";
  }
  throw InputError(
      fmt::format("{}: a value must be a number, a boolean, a string or an array", where));
}

std::string label_text(const toml::node& n) {
  if (auto i = n.value_exact<std::int64_t>()) return fmt::format("{}", *i);
  if (auto d = n.value_exact<double>()) return number_label(*d);
  if (auto b = n.value_exact<bool>()) return *b ? "on" : "off";
  if (auto s = n.value_exact<std::string>()) return safe_name(*s);
  if (const toml::array* a = n.as_array()) {
    std::string s;
    for (std::size_t k = 0; k < a->size(); ++k) {
      if (k) s += '-';
      s += label_text(*a->get(k));
    }
    return s;
  }
  return "_";
}

SweepValue single_value(const Entry& e, const std::string& file) {
  return {e.key, toml_text(*e.node, at(file, *e.node)), label_text(*e.node), line_of(*e.node)};
}

void check_sweep_keys(const toml::table& sweep, const std::string& file) {
  static const char* known[] = {"base", "replicas", "from", "set", "grid", "zip", "point", "slurm"};
  for (const auto& [k, v] : sweep) {
    const std::string name(k.str());
    if (std::find(std::begin(known), std::end(known), name) == std::end(known))
      throw InputError(fmt::format(
          "{}: unknown key 'sweep.{}' (known: base, replicas, from, set, grid, zip, point, "
          "slurm)",
          at(file, v), name));
  }
}

const toml::table* table_at(const toml::table& sweep, const char* name, const std::string& file) {
  const toml::node* n = sweep.get(name);
  if (!n) return nullptr;
  if (!n->is_table())
    throw InputError(
        fmt::format("{}: 'sweep.{}' must be a table ([sweep.{}])", at(file, *n), name, name));
  return n->as_table();
}

std::vector<const toml::table*> tables_at(const toml::table& sweep, const char* name,
                                          const std::string& file) {
  const toml::node* n = sweep.get(name);
  if (!n) return {};
  if (n->is_table()) return {n->as_table()};
  const toml::array* a = n->as_array();
  std::vector<const toml::table*> out;
  if (a)
    for (const auto& t : *a)
      if (t.is_table()) out.push_back(t.as_table());
  if (!a || out.size() != a->size())
    throw InputError(
        fmt::format("{}: 'sweep.{}' must be tables ([[sweep.{}]])", at(file, *n), name, name));
  return out;
}

}  // namespace densa::app::sweep_file
