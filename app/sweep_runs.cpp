#include "app/sweep_runs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <map>

#include "app/commands.hpp"
#include "app/start_from.hpp"
#include "app/sweep_run_name.hpp"
#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "io/config.hpp"

namespace densa::app::sweep_file {

namespace {

using engine::Parameters;

// Which value of a failed run's config the validation message is about: the first assignment
// whose key the message names.
const SweepValue* culprit(const std::string& message, const Assignment& point,
                          const Assignment& set) {
  for (const Assignment* a : {&point, &set})
    for (const auto& v : *a)
      if (message.find(v.key) != std::string::npos) return &v;
  return nullptr;
}

// The point's values in the order of the varied keys; a key given twice is refused.
Assignment ordered_values(const StatePoint& point, const std::vector<std::string>& varied_keys,
                          const std::string& file) {
  Assignment values = point.values;
  std::stable_sort(values.begin(), values.end(), [&](const SweepValue& a, const SweepValue& b) {
    return std::find(varied_keys.begin(), varied_keys.end(), a.key) <
           std::find(varied_keys.begin(), varied_keys.end(), b.key);
  });
  for (std::size_t k = 1; k < values.size(); ++k)
    if (values[k].key == values[k - 1].key)
      throw InputError(fmt::format("{} line {}: '{}' is given twice to one state point", file,
                                   values[k].line, values[k].key));
  return values;
}

// Validates the run's config `p` as `densa run` validates it (app/commands.hpp), with the line
// that set the value at fault, and its start (`densa run --from`).
void validate_run(const SweepSpec& spec, const std::string& file, const Parameters& p,
                  const SweepRun& run, const Assignment& values, const Assignment& set,
                  int from_line) {
  try {
    validate_output(p);
    engine::Simulation::validate(p);
  } catch (const InputError& e) {
    const SweepValue* v = culprit(e.what(), values, set);
    if (v)
      throw InputError(fmt::format("{} line {}: run '{}': {}", file, v->line, run.dir, e.what()));
    throw InputError(
        fmt::format("{} (base of {}): run '{}': {}", spec.base.string(), file, run.dir, e.what()));
  }
  if (!run.from.empty()) {
    try {
      check_start_from(p, run.from);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{} line {}: run '{}': {}", file, from_line, run.dir, e.what()));
    }
  }
}

// The run of `point` (its values ordered) with seed number `s`.
SweepRun make_run(const SweepSpec& spec, const std::string& file, const Parameters& base,
                  const Assignment& set, const StatePoint& point, const Assignment& values,
                  std::int64_t s, const std::map<std::string, std::string>& labels,
                  bool seed_varied) {
  SweepRun run;
  run.varied = values;
  run.from = point.from;
  Parameters p = base;
  for (const auto& v : set)
    io::apply_value(p, v.key, v.toml, fmt::format("{} line {}", file, v.line));
  for (const auto& v : values)
    io::apply_value(p, v.key, v.toml, fmt::format("{} line {}", file, v.line));
  if (spec.replicas > 0) p.system.seed = s;
  run.seed = p.system.seed;
  run.dir = run_dir_name(values, labels, run.seed, seed_varied);
  p.output.dir = run.dir;
  validate_run(spec, file, p, run, values, set, point.from_line);
  run.config_toml = io::config_to_toml(p);
  // The child reads config.toml back: it must give the same parameters.
  const Parameters back = io::parse_config(run.config_toml, run.dir + "/config.toml", {});
  if (io::config_to_toml(back) != run.config_toml)
    throw InputError(fmt::format("run '{}': its config does not read back as written", run.dir));
  run.config_hash = io::fnv1a(run.config_toml);
  run.params = std::move(p);
  return run;
}

// Refuses `run` when an earlier run of spec.runs has its directory (`by_dir`: directory ->
// index in spec.runs).
void check_unique_dir(const SweepSpec& spec, const std::string& file,
                      std::map<std::string, std::size_t>& by_dir, const SweepRun& run) {
  const auto [it, fresh] = by_dir.emplace(run.dir, spec.runs.size());
  if (fresh) return;
  const SweepRun& other = spec.runs[it->second];
  auto lines = [](const SweepRun& r) {
    std::string text;
    for (const auto& v : r.varied) text += fmt::format("{}{}", text.empty() ? "" : ", ", v.line);
    return text.empty() ? std::string("-") : text;
  };
  throw InputError(
      fmt::format("{}: two runs would get the same directory '{}' (the state points at line "
                  "{} and at line {}); "
                  "give the state points different values",
                  file, run.dir, lines(other), lines(run)));
}

}  // namespace

void add_runs(SweepSpec& spec, const std::string& file, const Parameters& base,
              const Assignment& set, const std::vector<StatePoint>& points, bool seed_varied) {
  const std::map<std::string, std::string> labels = varied_labels(spec.varied_keys);
  std::map<std::string, std::size_t> by_dir;
  const std::int64_t seeds = spec.replicas > 0 ? spec.replicas : 1;
  for (const auto& point : points) {
    const Assignment values = ordered_values(point, spec.varied_keys, file);
    for (std::int64_t s = 1; s <= seeds; ++s) {
      SweepRun run = make_run(spec, file, base, set, point, values, s, labels, seed_varied);
      check_unique_dir(spec, file, by_dir, run);
      spec.runs.push_back(std::move(run));
    }
  }
}

}  // namespace densa::app::sweep_file
