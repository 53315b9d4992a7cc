#include "app/collect_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "app/run_status.hpp"
#include "app/sweep_dir.hpp"
#include "engine/errors.hpp"
#include "engine/observables/thermo.hpp"
#include "io/summary.hpp"

namespace densa::app {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A CSV cell: quoted when it holds a comma, a quote or a newline.
std::string cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A number exactly (shortest round-trip form); no data is NaN.
std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

std::string value_text(const nlohmann::json& v) {
  if (v.is_number_integer()) return fmt::format("{}", v.get<std::int64_t>());
  if (v.is_number()) return number(v.get<double>());
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return v.get<std::string>();
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k) s += ", ";
    s += value_text(v[k]);
  }
  return s + "]";
}

// line += "," + text, without the temporary that GCC 12 warns about (-Wrestrict).
void append(std::string& line, const std::string& text) {
  line += ',';
  line += text;
}

double json_number(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : kNaN;  // null (NaN in summary.json) or absent
}

struct Row {
  std::string dir;
  std::vector<std::string> varied;  // text of each varied key's value
  std::int64_t seed = 0;
  RunStatus status;
  std::map<std::string, std::pair<double, double>> q;  // quantity -> (mean, err)
  std::map<std::string, std::string> plateau;          // quantity -> "true", "false", "NaN"
};

// summary.json's "plateau" of a steady quantity: "true", "false", or "NaN" where it has none (no
// error bar, or a summary that does not say).
std::string plateau_text(const nlohmann::json& v) {
  const auto it = v.find("plateau");
  if (it == v.end() || !it->is_boolean() || !v.contains("err") || v["err"].is_null()) return "NaN";
  return it->get<bool>() ? "true" : "false";
}

// The row of every run of the manifest, reading each run's directory; the steady quantities
// of the summaries that are not thermo columns are appended to `quantities`.
std::vector<Row> read_rows(const fs::path& dir, const nlohmann::json& manifest,
                           const std::vector<std::string>& varied,
                           std::vector<std::string>& quantities) {
  std::vector<Row> rows;
  for (const auto& r : manifest["runs"]) {
    Row row;
    row.dir = r["dir"].get<std::string>();
    row.seed = r.value("seed", std::int64_t{0});
    for (const auto& k : varied)
      row.varied.push_back(
          r.contains("values") && r["values"].contains(k) ? value_text(r["values"][k]) : "");
    const fs::path d = dir / row.dir;
    if (fs::is_directory(d)) row.status = inspect_run(d);
    if (const auto s = read_json(d / "summary.json")) {
      if (s->contains("steady") && (*s)["steady"].is_object())
        for (const auto& [q, v] : (*s)["steady"].items()) {
          if (!v.is_object()) continue;
          row.q[q] = {json_number(v.value("mean", nlohmann::json())),
                      json_number(v.value("err", nlohmann::json()))};
          row.plateau[q] = plateau_text(v);
          if (std::find(quantities.begin(), quantities.end(), q) == quantities.end())
            quantities.push_back(q);
        }
      if (s->contains("velocity_correlation") && (*s)["velocity_correlation"].is_object())
        row.q["xi"] = {json_number((*s)["velocity_correlation"].value("xi", nlohmann::json())),
                       kNaN};
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

// The header line: the columns `first`, then <q>_mean, <q>_err and (per run) <q>_plateau.
// Per run, <q>_plateau says whether <q>_err reached the blocking plateau (docs/model.md,
// "Steady-state statistics"); false marks a lower bound. xi has no error bar of its own.
std::string header_line(std::vector<std::string> first, const std::vector<std::string>& quantities,
                        bool plateau) {
  for (const auto& q : quantities) {
    first.push_back(q + "_mean");
    first.push_back(q + "_err");
    if (plateau && q != "xi") first.push_back(q + "_plateau");
  }
  std::string line;
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (k) line += ',';
    line += cell(first[k]);
  }
  return line + "\n";
}

// One line per run.
std::string run_table(const std::vector<Row>& rows, const std::vector<std::string>& varied,
                      const std::vector<std::string>& quantities) {
  std::vector<std::string> cols = {"dir"};
  cols.insert(cols.end(), varied.begin(), varied.end());
  for (const char* c : {"seed", "status", "exit_code", "strain"}) cols.push_back(c);
  std::string out = header_line(cols, quantities, true);
  for (const auto& r : rows) {
    std::string line = cell(r.dir);
    for (const auto& v : r.varied) append(line, cell(v));
    line += fmt::format(",{},{},{},{}", r.seed, cell(run_state_name(r.status.state)),
                        r.status.exit_code ? std::to_string(*r.status.exit_code) : "NaN",
                        number(r.status.strain));
    for (const auto& q : quantities) {
      const auto it = r.q.find(q);
      append(line, number(it == r.q.end() ? kNaN : it->second.first));
      append(line, number(it == r.q.end() ? kNaN : it->second.second));
      if (q == "xi") continue;
      const auto p = r.plateau.find(q);
      append(line, p == r.plateau.end() ? std::string("NaN") : p->second);
    }
    out += line + "\n";
  }
  return out;
}

// The mean of quantity `q` over the done runs `done` that have a value, and its standard error:
// mean = sum x / n; err = sqrt(sum (x - mean)^2 / (n - 1)) / sqrt(n) (NaN below two values).
std::pair<double, double> seed_mean_err(const std::vector<const Row*>& done, const std::string& q) {
  std::vector<double> x;
  for (const Row* r : done)
    if (auto it = r->q.find(q); it != r->q.end() && std::isfinite(it->second.first))
      x.push_back(it->second.first);
  double mean = kNaN, err = kNaN;
  if (!x.empty()) {
    mean = 0.0;
    for (const double v : x) mean += v;
    mean /= static_cast<double>(x.size());
  }
  if (x.size() >= 2) {
    double ss = 0.0;
    for (const double v : x) ss += (v - mean) * (v - mean);
    const double n = static_cast<double>(x.size());
    err = std::sqrt(ss / (n - 1.0)) / std::sqrt(n);
  }
  return {mean, err};
}

// One line per state point, in the order of their first run.
std::string state_table(const std::vector<Row>& rows, const std::vector<std::string>& varied,
                        const std::vector<std::string>& quantities) {
  std::vector<std::vector<const Row*>> groups;
  std::map<std::vector<std::string>, std::size_t> index;
  for (const auto& r : rows) {
    auto [it, fresh] = index.emplace(r.varied, groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(&r);
  }
  std::vector<std::string> cols = varied;
  cols.push_back("runs");
  cols.push_back("seeds");
  std::string out = header_line(cols, quantities, false);
  for (const auto& g : groups) {
    std::vector<const Row*> done;
    for (const Row* r : g)
      if (r->status.state == RunState::done) done.push_back(r);
    std::string line;
    for (std::size_t k = 0; k < varied.size(); ++k) {
      if (k) line += ',';
      line += cell(g.front()->varied[k]);
    }
    line += fmt::format("{}{},{}", varied.empty() ? "" : ",", g.size(), done.size());
    for (const auto& q : quantities) {
      const auto [mean, err] = seed_mean_err(done, q);
      append(line, number(mean));
      append(line, number(err));
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

std::string collect_table(const std::string& dir_name, bool by_state) {
  const fs::path dir = dir_name;
  const auto manifest = read_manifest(dir);
  if (!manifest)
    throw InputError(fmt::format("'{}' is not a sweep directory (no sweep.json)", dir.string()));
  std::vector<std::string> varied;
  for (const auto& k : (*manifest)["varied"])
    if (k.is_string() && k.get<std::string>() != "system.seed") varied.push_back(k);
  // The quantities: the thermo columns' order first, then any other in a summary.
  std::vector<std::string> quantities;
  for (const auto& c : engine::thermo_columns())
    if (c != "strain" && c != "time") quantities.push_back(c);
  const std::vector<Row> rows = read_rows(dir, *manifest, varied, quantities);
  quantities.push_back("xi");
  return by_state ? state_table(rows, varied, quantities) : run_table(rows, varied, quantities);
}

int collect_command(const CollectArgs& a) {
  const std::string table = collect_table(a.dir, a.by_state);
  if (a.out.empty()) {
    std::cout << table;
    return 0;
  }
  io::write_text_file(a.out, table);
  std::cerr << fmt::format("densa collect: {} written\n", a.out);
  return 0;
}

}  // namespace densa::app
