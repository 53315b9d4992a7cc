#include "app/sweep_axis.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>

#include "app/sweep_run_name.hpp"
#include "engine/errors.hpp"

namespace densa::app::sweep_file {

namespace {

constexpr std::int64_t kMaxValues = 100000;

// Values on a range are rounded to 12 significant digits: 0.5 + 3 * 0.01 is 0.53, not
// 0.53000000000000003, in the config and in the directory name.
double round12(double v) { return std::strtod(fmt::format("{:.12g}", v).c_str(), nullptr); }

// A range table as written: its ends, and its step or its number of values.
struct Range {
  double from = 0.0, to = 0.0;
  std::optional<double> step;
  const toml::node* num = nullptr;  // the `num` key (with `step` absent)
  bool log = false;
};

void check_range_keys(const std::string& key, const toml::table& r, const std::string& file) {
  for (const auto& [k, v] : r) {
    const std::string name(k.str());
    if (name != "from" && name != "to" && name != "step" && name != "num" && name != "log")
      throw InputError(fmt::format(
          "{}: unknown key '{}' in the range of '{}' (a range is {{ from, to, step }} or "
          "{{ from, to, num, log }})",
          at(file, v), name, key));
  }
}

Range read_range(const std::string& key, const toml::table& r, const std::string& file) {
  const std::string where = at(file, r);
  auto number = [&](const char* name) -> std::optional<double> {
    const toml::node* n = r.get(name);
    if (!n) return std::nullopt;
    if (auto d = n->value_exact<double>()) return *d;
    if (auto i = n->value_exact<std::int64_t>()) return static_cast<double>(*i);
    throw InputError(
        fmt::format("{}: '{}' of the range of '{}' must be a number", where, name, key));
  };
  check_range_keys(key, r, file);
  const auto from = number("from"), to = number("to"), step = number("step");
  const toml::node* num_node = r.get("num");
  const toml::node* log_node = r.get("log");
  if (!from || !to)
    throw InputError(fmt::format("{}: the range of '{}' needs 'from' and 'to'", where, key));
  if (step.has_value() == (num_node != nullptr))
    throw InputError(
        fmt::format("{}: the range of '{}' needs exactly one of 'step' and 'num'", where, key));
  Range range{*from, *to, step, num_node, false};
  if (log_node) {
    auto b = log_node->value_exact<bool>();
    if (!b)
      throw InputError(fmt::format("{}: 'log' of the range of '{}' must be true or false",
                                   at(file, *log_node), key));
    range.log = *b;
  }
  if (!std::isfinite(range.from) || !std::isfinite(range.to))
    throw InputError(fmt::format("{}: the range of '{}' must have finite ends", where, key));
  return range;
}

// from, from + step, ... up to `to` (within 1e-9 of a step).
std::vector<double> stepped_values(const Range& r, const std::string& key,
                                   const std::string& where) {
  if (r.log)
    throw InputError(
        fmt::format("{}: a log-spaced range of '{}' takes 'num', not 'step'", where, key));
  const double step = *r.step;
  const double span = r.to - r.from;
  if (!(std::isfinite(step) && step != 0.0) || (span != 0.0 && (span > 0) != (step > 0)))
    throw InputError(fmt::format(
        "{}: the step of the range of '{}' must be nonzero and go from 'from' towards 'to'", where,
        key));
  const double count = std::floor(span / step + 1e-9) + 1;
  if (count > kMaxValues)
    throw InputError(
        fmt::format("{}: the range of '{}' has more than {} values", where, key, kMaxValues));
  std::vector<double> v;
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(count); ++i)
    v.push_back(round12(r.from + static_cast<double>(i) * step));
  return v;
}

// `num` values from `from` to `to` (both included), evenly spaced or log-spaced.
std::vector<double> spaced_values(const Range& r, const std::string& key, const std::string& where,
                                  const std::string& file) {
  auto num = r.num->value_exact<std::int64_t>();
  if (!num || *num < 1 || *num > kMaxValues)
    throw InputError(fmt::format("{}: 'num' of the range of '{}' must be an integer in [1, {}]",
                                 at(file, *r.num), key, kMaxValues));
  if (r.log && !(r.from > 0 && r.to > 0))
    throw InputError(
        fmt::format("{}: a log-spaced range of '{}' needs positive 'from' and 'to'", where, key));
  std::vector<double> v;
  for (std::int64_t i = 0; i < *num; ++i) {
    if (i == *num - 1 && *num > 1) {
      v.push_back(r.to);
      break;
    }
    const double t = *num > 1 ? static_cast<double>(i) / static_cast<double>(*num - 1) : 0.0;
    // log: from (to/from)^t; linear: from + t (to - from)
    v.push_back(
        round12(r.log ? r.from * std::pow(r.to / r.from, t) : r.from + t * (r.to - r.from)));
  }
  return v;
}

// The range's numbers as values of `key`: integers for an integer key (refusing a fraction).
std::vector<SweepValue> key_values(const std::string& key, const std::vector<double>& v, int line,
                                   const std::string& where) {
  const bool integer = default_of(key)->is_number_integer();
  std::vector<SweepValue> out;
  for (const double x : v) {
    SweepValue sv{key, "", "", line};
    if (integer) {
      if (x != std::round(x))
        throw InputError(fmt::format("{}: the range of '{}' gives {}, but the key takes integers",
                                     where, key, x));
      sv.toml = fmt::format("{}", static_cast<std::int64_t>(x));
      sv.label = sv.toml;
    } else {
      sv.toml = float_text(x);
      sv.label = number_label(x);
    }
    out.push_back(std::move(sv));
  }
  return out;
}

}  // namespace

std::vector<SweepValue> range_values(const std::string& key, const toml::table& r,
                                     const std::string& file) {
  const std::string where = at(file, r);
  const Range range = read_range(key, r, file);
  const std::vector<double> v =
      range.step ? stepped_values(range, key, where) : spaced_values(range, key, where, file);
  return key_values(key, v, line_of(r), where);
}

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

}  // namespace densa::app::sweep_file
