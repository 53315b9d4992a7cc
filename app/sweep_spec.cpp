#include "app/sweep_spec.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <algorithm>

#include "app/sweep_grid.hpp"
#include "app/sweep_runs.hpp"
#include "app/sweep_slurm_table.hpp"
#include "app/sweep_toml.hpp"
#include "engine/errors.hpp"
#include "io/config.hpp"

namespace densa::app {

namespace fs = std::filesystem;
using engine::Parameters;
using namespace sweep_file;

namespace {

// The [sweep] table of the file, parsed into `root` (the nodes the spec reads point into it).
const toml::table& read_sweep_table(const fs::path& file_in, const std::string& file,
                                    toml::table& root) {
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
  return *sweep;
}

// The base config, relative to the sweep file (its absolute path into spec.base).
Parameters read_base(const toml::table& sweep, const std::string& file, SweepSpec& spec) {
  const toml::node* base_node = sweep.get("base");
  if (!base_node)
    throw InputError(fmt::format("{}: 'sweep.base' (the base config) is missing", file));
  auto base_name = base_node->value_exact<std::string>();
  if (!base_name)
    throw InputError(
        fmt::format("{}: 'sweep.base' must be a string (a config file)", at(file, *base_node)));
  std::error_code ec;
  spec.base = fs::absolute(spec.file.parent_path() / *base_name, ec);
  if (!fs::is_regular_file(spec.base))
    throw InputError(fmt::format("{}: the base config '{}' does not exist (looked for '{}')",
                                 at(file, *base_node), *base_name, spec.base.string()));
  return io::load_config(spec.base.string(), {});
}

// sweep.replicas (0: none given).
std::int64_t read_replicas(const toml::table& sweep, const std::string& file) {
  const toml::node* r = sweep.get("replicas");
  if (!r) return 0;
  auto k = r->value_exact<std::int64_t>();
  if (!k || *k < 1 || *k > 100000)
    throw InputError(
        fmt::format("{}: 'sweep.replicas' must be an integer in [1, 100000]", at(file, *r)));
  return *k;
}

// The fixed overrides of [sweep.set].
Assignment read_set(const toml::table& sweep, const std::string& file) {
  Assignment set;
  if (const toml::table* t = table_at(sweep, "set", file))
    for (const auto& e : entries(*t, file, "sweep.set")) set.push_back(single_value(e, file));
  return set;
}

// Where runs start from ([sweep] from, or a point's own): a run directory (its checkpoint.bin)
// or a checkpoint file, relative to the sweep file.
fs::path resolve_from(const toml::node& n, const SweepSpec& spec, const std::string& file) {
  auto s = n.value_exact<std::string>();
  if (!s)
    throw InputError(
        fmt::format("{}: 'from' must be a string (a run directory or a checkpoint)", at(file, n)));
  fs::path f = spec.file.parent_path() / *s;
  if (fs::is_directory(f)) f /= "checkpoint.bin";
  if (!fs::is_regular_file(f))
    throw InputError(fmt::format("{}: 'from': no checkpoint at '{}'", at(file, n), f.string()));
  std::error_code ec;
  return fs::absolute(f, ec);
}

// The [[sweep.point]] tables, after the grid's points; their keys are noted in `varied`.
void add_explicit_points(const toml::table& sweep, const std::string& file, const SweepSpec& spec,
                         VariedKeys& varied, std::vector<StatePoint>& points) {
  for (const toml::table* t : tables_at(sweep, "point", file)) {
    const auto es = entries(*t, file, "sweep.point", {"from"});
    if (es.empty() && !t->contains("from"))
      throw InputError(fmt::format("{}: an empty [[sweep.point]]", at(file, *t)));
    StatePoint p;
    for (const auto& e : es) {
      p.values.push_back(single_value(e, file));
      varied.note(e.key, line_of(*e.node));
    }
    if (const toml::node* f = t->get("from")) {
      p.from = resolve_from(*f, spec, file);
      p.from_line = line_of(*f);
    }
    points.push_back(std::move(p));
  }
}

// Conflicts between the parts of the file: a key both set and varied; replicas with a seed of
// the file's own.
void check_conflicts(const toml::table& sweep, const std::string& file, const SweepSpec& spec,
                     const Assignment& set, const VariedKeys& varied) {
  for (const auto& s : set) {
    if (varied.contains(s.key))
      throw InputError(fmt::format("{} line {}: '{}' is both set (line {}) and varied (line {})",
                                   file, s.line, s.key, s.line, varied.line.at(s.key)));
  }
  const bool seed_given = varied.contains("system.seed") ||
                          std::any_of(set.begin(), set.end(),
                                      [](const SweepValue& v) { return v.key == "system.seed"; });
  if (spec.replicas > 0 && seed_given)
    throw InputError(fmt::format(
        "{}: 'sweep.replicas' sets system.seed = 1..{}; do not also set or vary 'system.seed'",
        at(file, *sweep.get("replicas")), spec.replicas));
}

}  // namespace

SweepSpec load_sweep(const fs::path& file_in) {
  SweepSpec spec;
  const std::string file = file_in.string();
  std::error_code ec;
  spec.file = fs::absolute(file_in, ec);
  toml::table root;
  const toml::table& sweep = read_sweep_table(file_in, file, root);
  const Parameters base = read_base(sweep, file, spec);
  spec.replicas = read_replicas(sweep, file);
  const Assignment set = read_set(sweep, file);

  VariedKeys varied;
  std::vector<StatePoint> points = grid_points(grid_axes(sweep, file, varied), file);
  StatePoint start;  // [sweep] from: where the runs of a point without its own `from` start
  if (const toml::node* f = sweep.get("from")) {
    start.from = resolve_from(*f, spec, file);
    start.from_line = line_of(*f);
  }
  add_explicit_points(sweep, file, spec, varied, points);
  if (points.empty()) points.push_back({});  // no grid: one state point, the base with the set
  for (auto& p : points)
    if (p.from.empty()) {
      p.from = start.from;
      p.from_line = start.from_line;
    }

  check_conflicts(sweep, file, spec, set, varied);
  if (const toml::table* s = table_at(sweep, "slurm", file)) read_slurm(*s, file, spec.slurm);
  spec.varied_keys = varied.keys;
  add_runs(spec, file, base, set, points, varied.contains("system.seed"));
  return spec;
}

}  // namespace densa::app
