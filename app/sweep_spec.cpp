#include "app/sweep_spec.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.hpp"
#include "app/start_from.hpp"
#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"

namespace densa::app {

namespace fs = std::filesystem;
using engine::Parameters;

std::string key_label(const std::string& key) {
  static const std::map<std::string, std::string> short_names = {
      {"system.phi", "phi"},          {"active.force", "fa"},          {"active.fraction", "ca"},
      {"active.persistence", "tau"},  {"contact.friction", "mu"},      {"fluid.viscosity", "eta"},
      {"lubrication.enabled", "lub"}, {"active.start_strain", "start"}};
  if (auto it = short_names.find(key); it != short_names.end()) return it->second;
  const auto dot = key.find('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

namespace {

// A value of the sweep file that is one of the runs' overrides, with where it came from.
using Assignment = std::vector<SweepValue>;

struct Entry {
  std::string key;  // "section.key"
  const toml::node* node;
};

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

std::string at(const std::string& file, const toml::node& n) {
  return line_of(n) > 0 ? fmt::format("{} line {}", file, line_of(n)) : file;
}

const nlohmann::json& defaults() {
  static const nlohmann::json j = io::config_to_json(Parameters{});
  return j;
}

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

// The entries of a [sweep.set]/[sweep.grid]/[[sweep.zip]]/[[sweep.point]] table in file order:
// "section.key" = value (quoted) or section.key = value (a dotted key: a nested table). Keys
// that are not config keys are refused here, naming the line.
std::vector<Entry> entries(const toml::table& t, const std::string& file,
                           const std::string& table_name,
                           const std::vector<std::string>& extra_keys = {}) {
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

// A TOML value as TOML text (what io::apply_value reads back).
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

// The characters a directory name keeps; others become '_'.
std::string safe_name(const std::string& s) {
  std::string out;
  for (const char c : s)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') ? c : '_';
  return out;
}

std::string label_text(const toml::node& n) {
  if (auto i = n.value_exact<std::int64_t>()) return fmt::format("{}", *i);
  if (auto d = n.value_exact<double>()) return fmt::format("{:.6g}", *d);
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

// Values on a range are rounded to 12 significant digits: 0.5 + 3 * 0.01 is 0.53, not
// 0.53000000000000003, in the config and in the directory name.
double round12(double v) { return std::strtod(fmt::format("{:.12g}", v).c_str(), nullptr); }

std::vector<SweepValue> range_values(const std::string& key, const toml::table& r,
                                     const std::string& file) {
  const std::string where = at(file, r);
  auto number = [&](const char* name) -> std::optional<double> {
    const toml::node* n = r.get(name);
    if (!n) return std::nullopt;
    if (auto d = n->value_exact<double>()) return *d;
    if (auto i = n->value_exact<std::int64_t>()) return static_cast<double>(*i);
    throw InputError(
        fmt::format("{}: '{}' of the range of '{}' must be a number", where, name, key));
  };
  for (const auto& [k, v] : r) {
    const std::string name(k.str());
    if (name != "from" && name != "to" && name != "step" && name != "num" && name != "log")
      throw InputError(fmt::format(
          "{}: unknown key '{}' in the range of '{}' (a range is {{ from, to, step }} or "
          "{{ from, to, num, log }})",
          at(file, v), name, key));
  }
  const auto from = number("from"), to = number("to"), step = number("step");
  const toml::node* num_node = r.get("num");
  const toml::node* log_node = r.get("log");
  if (!from || !to)
    throw InputError(fmt::format("{}: the range of '{}' needs 'from' and 'to'", where, key));
  if (step.has_value() == (num_node != nullptr))
    throw InputError(
        fmt::format("{}: the range of '{}' needs exactly one of 'step' and 'num'", where, key));
  bool log = false;
  if (log_node) {
    auto b = log_node->value_exact<bool>();
    if (!b)
      throw InputError(fmt::format("{}: 'log' of the range of '{}' must be true or false",
                                   at(file, *log_node), key));
    log = *b;
  }
  if (!std::isfinite(*from) || !std::isfinite(*to))
    throw InputError(fmt::format("{}: the range of '{}' must have finite ends", where, key));
  std::vector<double> v;
  constexpr std::int64_t kMaxValues = 100000;
  if (step) {
    if (log)
      throw InputError(
          fmt::format("{}: a log-spaced range of '{}' takes 'num', not 'step'", where, key));
    const double span = *to - *from;
    if (!(std::isfinite(*step) && *step != 0.0) || (span != 0.0 && (span > 0) != (*step > 0)))
      throw InputError(fmt::format(
          "{}: the step of the range of '{}' must be nonzero and go from 'from' towards 'to'",
          where, key));
    const double count = std::floor(span / *step + 1e-9) + 1;
    if (count > kMaxValues)
      throw InputError(
          fmt::format("{}: the range of '{}' has more than {} values", where, key, kMaxValues));
    for (std::int64_t i = 0; i < static_cast<std::int64_t>(count); ++i)
      v.push_back(round12(*from + static_cast<double>(i) * *step));
  } else {
    auto num = num_node->value_exact<std::int64_t>();
    if (!num || *num < 1 || *num > kMaxValues)
      throw InputError(fmt::format("{}: 'num' of the range of '{}' must be an integer in [1, {}]",
                                   at(file, *num_node), key, kMaxValues));
    if (log && !(*from > 0 && *to > 0))
      throw InputError(
          fmt::format("{}: a log-spaced range of '{}' needs positive 'from' and 'to'", where, key));
    for (std::int64_t i = 0; i < *num; ++i) {
      if (i == *num - 1 && *num > 1) {
        v.push_back(*to);
        break;
      }
      const double t = *num > 1 ? static_cast<double>(i) / static_cast<double>(*num - 1) : 0.0;
      // log: from (to/from)^t; linear: from + t (to - from)
      v.push_back(round12(log ? *from * std::pow(*to / *from, t) : *from + t * (*to - *from)));
    }
  }
  const bool integer = default_of(key)->is_number_integer();
  std::vector<SweepValue> out;
  for (const double x : v) {
    SweepValue sv{key, "", "", line_of(r)};
    if (integer) {
      if (x != std::round(x))
        throw InputError(fmt::format("{}: the range of '{}' gives {}, but the key takes integers",
                                     where, key, x));
      sv.toml = fmt::format("{}", static_cast<std::int64_t>(x));
      sv.label = sv.toml;
    } else {
      sv.toml = float_text(x);
      sv.label = fmt::format("{:.6g}", x);
    }
    out.push_back(std::move(sv));
  }
  return out;
}

// The values of one axis of the grid (an array of values or a range table).
std::vector<SweepValue> axis_values(const Entry& e, const std::string& file,
                                    const std::string& table_name) {
  const std::string where = at(file, *e.node);
  if (const toml::table* r = e.node->as_table()) return range_values(e.key, *r, file);
  const toml::array* a = e.node->as_array();
  if (!a)
    throw InputError(
        fmt::format("{}: '{}' in [{}] must be an array of values or a range {{ from, to, step }} / "
                    "{{ from, to, num, log }}",
                    where, e.key, table_name));
  if (a->empty())
    throw InputError(
        fmt::format("{}: empty grid: '{}' in [{}] has no values", where, e.key, table_name));
  std::vector<SweepValue> out;
  for (const auto& v : *a) {
    const int line = line_of(v) > 0 ? line_of(v) : line_of(*e.node);
    out.push_back({e.key, toml_text(v, where), label_text(v), line});
  }
  return out;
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

// The tables of [[sweep.NAME]] (an array of tables; a single [sweep.NAME] table is one).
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

void read_slurm(const toml::table& t, const std::string& file, SlurmOptions& s) {
  for (const auto& [k, node] : t) {
    // A reference of its own: a lambda may not capture a structured binding (clang 14).
    const toml::node& v = node;
    const std::string name(k.str());
    const std::string where = at(file, v);
    auto text = [&]() {
      auto str = v.value_exact<std::string>();
      if (!str) throw InputError(fmt::format("{}: 'sweep.slurm.{}' must be a string", where, name));
      if (str->find('\n') != std::string::npos)
        throw InputError(fmt::format("{}: 'sweep.slurm.{}' must be one line", where, name));
      return *str;
    };
    auto count = [&](std::int64_t lo) {
      auto i = v.value_exact<std::int64_t>();
      if (!i || *i < lo || *i > 1'000'000)
        throw InputError(
            fmt::format("{}: 'sweep.slurm.{}' must be an integer >= {}", where, name, lo));
      return static_cast<int>(*i);
    };
    if (name == "partition") {
      s.partition = text();
    } else if (name == "time") {
      s.time = text();
    } else if (name == "account") {
      s.account = text();
    } else if (name == "job_name") {
      s.job_name = text();
    } else if (name == "signal_seconds") {
      s.signal_seconds = count(1);
    } else if (name == "max_parallel") {
      s.max_parallel = count(0);
    } else if (name == "extra") {
      const toml::array* a = v.as_array();
      if (!a)
        throw InputError(fmt::format(
            "{}: 'sweep.slurm.extra' must be an array of sbatch options, e.g. [\"--mem=2G\"]",
            where));
      for (const auto& e : *a) {
        auto str = e.value_exact<std::string>();
        if (!str || str->empty() || str->find('\n') != std::string::npos)
          throw InputError(fmt::format(
              "{}: 'sweep.slurm.extra' must hold one-line strings such as \"--mem=2G\"", where));
        s.extra.push_back(*str);
      }
    } else {
      throw InputError(fmt::format(
          "{}: unknown key 'sweep.slurm.{}' (known: partition, time, account, job_name, extra, "
          "signal_seconds, max_parallel)",
          where, name));
    }
  }
}

// Which value of a failed run's config the validation message is about: the first assignment
// whose key the message names.
const SweepValue* culprit(const std::string& message, const Assignment& point,
                          const Assignment& set) {
  for (const Assignment* a : {&point, &set})
    for (const auto& v : *a)
      if (message.find(v.key) != std::string::npos) return &v;
  return nullptr;
}

}  // namespace

SweepSpec load_sweep(const fs::path& file_in) {
  SweepSpec spec;
  const std::string file = file_in.string();
  std::error_code ec;
  spec.file = fs::absolute(file_in, ec);
  toml::table root;
  try {
    root = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    if (!fs::exists(file_in)) throw InputError(fmt::format("cannot read sweep file '{}'", file));
    throw InputError(fmt::format("{} line {}, column {}: {}", file, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  for (const auto& [k, v] : root)
    if (k.str() != "sweep")
      throw InputError(fmt::format("{}: unknown section [{}]: a sweep file has one [sweep] table",
                                   at(file, v), k.str()));
  const toml::table* sweep = root["sweep"].as_table();
  if (!sweep) throw InputError(fmt::format("{}: no [sweep] table", file));
  check_sweep_keys(*sweep, file);

  // The base config, relative to the sweep file.
  const toml::node* base_node = sweep->get("base");
  if (!base_node)
    throw InputError(fmt::format("{}: 'sweep.base' (the base config) is missing", file));
  auto base_name = base_node->value_exact<std::string>();
  if (!base_name)
    throw InputError(
        fmt::format("{}: 'sweep.base' must be a string (a config file)", at(file, *base_node)));
  spec.base = fs::absolute(spec.file.parent_path() / *base_name, ec);
  if (!fs::is_regular_file(spec.base))
    throw InputError(fmt::format("{}: the base config '{}' does not exist (looked for '{}')",
                                 at(file, *base_node), *base_name, spec.base.string()));
  const Parameters base = io::load_config(spec.base.string(), {});

  if (const toml::node* r = sweep->get("replicas")) {
    auto k = r->value_exact<std::int64_t>();
    if (!k || *k < 1 || *k > 100000)
      throw InputError(
          fmt::format("{}: 'sweep.replicas' must be an integer in [1, 100000]", at(file, *r)));
    spec.replicas = *k;
  }

  // Fixed overrides.
  Assignment set;
  if (const toml::table* t = table_at(*sweep, "set", file))
    for (const auto& e : entries(*t, file, "sweep.set")) set.push_back(single_value(e, file));

  // Axes: each grid key, and each zip group (its keys varied together).
  std::vector<std::vector<Assignment>> axes;
  std::map<std::string, int> varied_line;  // key -> first line that varies it
  auto note_varied = [&](const std::string& key, int line) {
    if (!varied_line.count(key)) {
      varied_line[key] = line;
      spec.varied_keys.push_back(key);
    }
  };
  std::vector<std::pair<const toml::node*, std::vector<Assignment>>> ordered_axes;
  if (const toml::table* grid = table_at(*sweep, "grid", file)) {
    const auto es = entries(*grid, file, "sweep.grid");
    if (es.empty())
      throw InputError(fmt::format("{}: empty grid: [sweep.grid] has no keys", at(file, *grid)));
    for (const auto& e : es) {
      std::vector<Assignment> axis;
      for (auto& v : axis_values(e, file, "sweep.grid")) axis.push_back({v});
      ordered_axes.emplace_back(e.node, std::move(axis));
    }
  }
  for (const toml::table* zip : tables_at(*sweep, "zip", file)) {
    const auto es = entries(*zip, file, "sweep.zip");
    if (es.empty())
      throw InputError(fmt::format("{}: empty grid: [[sweep.zip]] has no keys", at(file, *zip)));
    std::vector<Assignment> axis;
    std::string first_key;
    for (const auto& e : es) {
      const auto values = axis_values(e, file, "sweep.zip");
      if (axis.empty()) {
        axis.resize(values.size());
        first_key = e.key;
      } else if (values.size() != axis.size()) {
        throw InputError(fmt::format(
            "{}: the zipped keys must have as many values each: '{}' has {}, '{}' has {}",
            at(file, *e.node), first_key, axis.size(), e.key, values.size()));
      }
      for (std::size_t k = 0; k < values.size(); ++k) axis[k].push_back(values[k]);
    }
    ordered_axes.emplace_back(es.front().node, std::move(axis));
  }
  std::stable_sort(ordered_axes.begin(), ordered_axes.end(),
                   [](const auto& a, const auto& b) { return before(a.first, b.first); });
  for (auto& [node, axis] : ordered_axes) {
    for (const auto& v : axis.front()) note_varied(v.key, v.line);
    axes.push_back(std::move(axis));
  }

  // The grid's state points: the Cartesian product of the axes, the last varying fastest.
  struct Point {
    Assignment values;
    fs::path from;
    int from_line = 0;
  };
  std::vector<Point> points;
  if (!axes.empty()) {
    std::vector<std::size_t> idx(axes.size(), 0);
    while (true) {
      Point p;
      for (std::size_t a = 0; a < axes.size(); ++a)
        for (const auto& v : axes[a][idx[a]]) p.values.push_back(v);
      points.push_back(std::move(p));
      std::size_t a = axes.size();
      while (a > 0 && ++idx[a - 1] == axes[a - 1].size()) idx[--a] = 0;
      if (a == 0) break;
      if (points.size() > 1'000'000)
        throw InputError(fmt::format("{}: the grid has more than a million state points", file));
    }
  }

  // Where runs start from: [sweep] from, or a point's own.
  auto resolve_from = [&](const toml::node& n) -> fs::path {
    auto s = n.value_exact<std::string>();
    if (!s)
      throw InputError(fmt::format("{}: 'from' must be a string (a run directory or a checkpoint)",
                                   at(file, n)));
    fs::path f = spec.file.parent_path() / *s;
    if (fs::is_directory(f)) f /= "checkpoint.bin";
    if (!fs::is_regular_file(f))
      throw InputError(fmt::format("{}: 'from': no checkpoint at '{}'", at(file, n), f.string()));
    return fs::absolute(f, ec);
  };
  fs::path sweep_from;
  int sweep_from_line = 0;
  if (const toml::node* f = sweep->get("from")) {
    sweep_from = resolve_from(*f);
    sweep_from_line = line_of(*f);
  }

  // Explicit points.
  const auto point_tables = tables_at(*sweep, "point", file);
  for (const toml::table* t : point_tables) {
    const auto es = entries(*t, file, "sweep.point", {"from"});
    if (es.empty() && !t->contains("from"))
      throw InputError(fmt::format("{}: an empty [[sweep.point]]", at(file, *t)));
    Point p;
    for (const auto& e : es) {
      p.values.push_back(single_value(e, file));
      note_varied(e.key, line_of(*e.node));
    }
    if (const toml::node* f = t->get("from")) {
      p.from = resolve_from(*f);
      p.from_line = line_of(*f);
    }
    points.push_back(std::move(p));
  }
  if (points.empty()) points.push_back({});  // no grid: one state point, the base with the set

  // Conflicts between the parts of the file.
  for (const auto& s : set) {
    if (varied_line.count(s.key))
      throw InputError(fmt::format("{} line {}: '{}' is both set (line {}) and varied (line {})",
                                   file, s.line, s.key, s.line, varied_line[s.key]));
  }
  const bool seed_given = varied_line.count("system.seed") > 0 ||
                          std::any_of(set.begin(), set.end(),
                                      [](const SweepValue& v) { return v.key == "system.seed"; });
  if (spec.replicas > 0 && seed_given)
    throw InputError(fmt::format(
        "{}: 'sweep.replicas' sets system.seed = 1..{}; do not also set or vary 'system.seed'",
        at(file, *sweep->get("replicas")), spec.replicas));
  if (const toml::table* s = table_at(*sweep, "slurm", file)) read_slurm(*s, file, spec.slurm);

  // Directory-name labels of the varied keys: the short name, or "section_key" where two
  // varied keys would share one.
  std::map<std::string, std::string> labels;
  for (const auto& k : spec.varied_keys) {
    const std::string l = key_label(k);
    const bool shared = std::count_if(spec.varied_keys.begin(), spec.varied_keys.end(),
                                      [&](const std::string& o) { return key_label(o) == l; }) > 1;
    labels[k] = shared ? safe_name(k) : l;
  }
  const bool seed_varied = varied_line.count("system.seed") > 0;

  // The runs: every state point with every seed.
  std::map<std::string, std::size_t> by_dir;
  const std::int64_t seeds = spec.replicas > 0 ? spec.replicas : 1;
  for (const auto& point : points) {
    // The point's values in the order of the varied keys.
    Assignment values = point.values;
    std::stable_sort(values.begin(), values.end(), [&](const SweepValue& a, const SweepValue& b) {
      return std::find(spec.varied_keys.begin(), spec.varied_keys.end(), a.key) <
             std::find(spec.varied_keys.begin(), spec.varied_keys.end(), b.key);
    });
    for (std::size_t k = 1; k < values.size(); ++k)
      if (values[k].key == values[k - 1].key)
        throw InputError(fmt::format("{} line {}: '{}' is given twice to one state point", file,
                                     values[k].line, values[k].key));
    for (std::int64_t s = 1; s <= seeds; ++s) {
      SweepRun run;
      run.varied = values;
      run.from = point.from.empty() ? sweep_from : point.from;
      const int from_line = point.from.empty() ? sweep_from_line : point.from_line;
      std::string name;
      for (const auto& v : values) {
        if (!name.empty()) name += '_';
        name += labels[v.key] + v.label;
      }
      Parameters p = base;
      for (const auto& v : set)
        io::apply_value(p, v.key, v.toml, fmt::format("{} line {}", file, v.line));
      for (const auto& v : values)
        io::apply_value(p, v.key, v.toml, fmt::format("{} line {}", file, v.line));
      if (spec.replicas > 0) p.system.seed = s;
      run.seed = p.system.seed;
      if (!seed_varied) name += fmt::format("{}s{}", name.empty() ? "" : "_", run.seed);
      run.dir = name;
      p.output.dir = run.dir;
      // Validated as `densa run` validates (app/commands.hpp), with the line that set the value.
      try {
        validate_output(p);
        engine::Simulation::validate(p);
      } catch (const InputError& e) {
        const SweepValue* v = culprit(e.what(), values, set);
        if (v)
          throw InputError(
              fmt::format("{} line {}: run '{}': {}", file, v->line, run.dir, e.what()));
        throw InputError(fmt::format("{} (base of {}): run '{}': {}", spec.base.string(), file,
                                     run.dir, e.what()));
      }
      if (!run.from.empty()) {
        try {
          check_start_from(p, run.from);
        } catch (const InputError& e) {
          throw InputError(
              fmt::format("{} line {}: run '{}': {}", file, from_line, run.dir, e.what()));
        }
      }
      run.config_toml = io::config_to_toml(p);
      // The child reads config.toml back: it must give the same parameters.
      const Parameters back = io::parse_config(run.config_toml, run.dir + "/config.toml", {});
      if (io::config_to_toml(back) != run.config_toml)
        throw InputError(
            fmt::format("run '{}': its config does not read back as written", run.dir));
      run.config_hash = io::fnv1a(run.config_toml);
      run.params = std::move(p);
      if (auto [it, fresh] = by_dir.emplace(run.dir, spec.runs.size()); !fresh) {
        const SweepRun& other = spec.runs[it->second];
        auto lines = [](const SweepRun& r) {
          std::string text;
          for (const auto& v : r.varied)
            text += fmt::format("{}{}", text.empty() ? "" : ", ", v.line);
          return text.empty() ? std::string("-") : text;
        };
        throw InputError(
            fmt::format("{}: two runs would get the same directory '{}' (the state points at line "
                        "{} and at line {}); "
                        "give the state points different values",
                        file, run.dir, lines(other), lines(run)));
      }
      spec.runs.push_back(std::move(run));
    }
  }
  return spec;
}

}  // namespace densa::app
