#include "app/sweep_dir.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "app/run_status.hpp"
#include "engine/errors.hpp"
#include "io/config.hpp"
#include "io/summary.hpp"

namespace densa::app {

namespace fs = std::filesystem;

std::string hex64(std::uint64_t v) { return fmt::format("{:016x}", v); }

nlohmann::json sweep_manifest(const SweepSpec& spec) {
  nlohmann::json m;
  m["format"] = "densa-sweep";
  m["version"] = 1;
  m["sweep_file"] = spec.file.string();
  m["base"] = spec.base.string();
  m["varied"] = spec.varied_keys;
  m["replicas"] = spec.replicas;
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& r : spec.runs) {
    const nlohmann::json config = io::config_to_json(r.params);
    nlohmann::json values = nlohmann::json::object();
    for (const auto& k : spec.varied_keys) {
      const auto dot = k.find('.');
      values[k] = config[k.substr(0, dot)][k.substr(dot + 1)];
    }
    nlohmann::json set = nlohmann::json::array();
    for (const auto& v : r.varied) set.push_back(v.key);
    runs.push_back(
        {{"dir", r.dir},
         {"seed", r.seed},
         {"values", values},
         {"varied_here", set},
         {"strain", r.params.shear.strain},
         {"from", r.from.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.from.string())},
         {"config_hash", hex64(r.config_hash)}});
  }
  m["runs"] = runs;
  return m;
}

std::optional<nlohmann::json> read_manifest(const fs::path& dir) {
  const fs::path f = dir / "sweep.json";
  if (!fs::exists(f)) return std::nullopt;
  std::ifstream in(f);
  nlohmann::json m;
  try {
    m = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("'{}' is not a sweep manifest: {}", f.string(), e.what()));
  }
  if (!m.is_object() || m.value("format", "") != "densa-sweep" || !m.contains("runs") ||
      !m["runs"].is_array())
    throw InputError(fmt::format("'{}' is not a densa sweep manifest", f.string()));
  for (const auto& r : m["runs"])
    if (!r.is_object() || !r.contains("dir") || !r["dir"].is_string())
      throw InputError(fmt::format("'{}': a run without a 'dir'", f.string()));
  return m;
}

nlohmann::json with_recognised_configs(nlohmann::json old, const SweepSpec& spec,
                                       const fs::path& dir) {
  for (auto& entry : old["runs"]) {
    const std::string run_dir = entry.value("dir", "");
    const auto r = std::find_if(spec.runs.begin(), spec.runs.end(),
                                [&](const SweepRun& s) { return s.dir == run_dir; });
    if (r == spec.runs.end() || entry.value("config_hash", "") == hex64(r->config_hash)) continue;
    try {
      engine::Parameters on_disk = io::load_config((dir / run_dir / "config.toml").string(), {});
      // The run writes its config.toml with the thread count and prefetch it ran with.
      on_disk.run.threads = r->params.run.threads;
      on_disk.run.prefetch = r->params.run.prefetch;
      if (io::config_to_json(on_disk) == io::config_to_json(r->params))
        entry["config_hash"] = hex64(r->config_hash);
    } catch (const InputError&) {
      // no config.toml, or not this sweep's run: its hash stays, and the difference is reported
    }
  }
  return old;
}

std::optional<std::uint64_t> manifest_hash(const nlohmann::json& manifest, const std::string& dir) {
  for (const auto& r : manifest["runs"])
    if (r.value("dir", "") == dir) {
      const std::string h = r.value("config_hash", "");
      return h.empty() ? std::nullopt : std::optional(std::stoull(h, nullptr, 16));
    }
  return std::nullopt;
}

std::string manifest_difference(const nlohmann::json& old, const nlohmann::json& now) {
  std::map<std::string, std::string> a, b;
  for (const auto& r : old["runs"]) a[r.value("dir", "")] = r.value("config_hash", "");
  for (const auto& r : now["runs"]) b[r.value("dir", "")] = r.value("config_hash", "");
  for (const auto& [dir, hash] : b) {
    const auto it = a.find(dir);
    if (it == a.end()) return fmt::format("run '{}' is not in it", dir);
    if (it->second != hash) return fmt::format("run '{}' has another config there", dir);
  }
  for (const auto& [dir, hash] : a)
    if (!b.count(dir)) return fmt::format("it has a run '{}' that this sweep does not", dir);
  return "";
}

namespace {

std::string lock_text() {
  nlohmann::json j = {{"pid", static_cast<long>(::getpid())},
                      {"host", this_host()},
                      {"start", static_cast<long>(std::time(nullptr))},
                      {"command", "densa sweep"}};
  return j.dump() + "\n";
}

bool create_exclusive(const fs::path& f, const std::string& text) {
  const int fd = ::open(f.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  return ok;
}

}  // namespace

SweepLock::SweepLock(const fs::path& dir) : file_(dir / "sweep.lock") {
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (create_exclusive(file_, lock_text())) return;
    std::ifstream in(file_);
    nlohmann::json holder;
    try {
      holder = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
      holder = nlohmann::json::object();
    }
    const long pid = holder.value("pid", 0L);
    const std::string host = holder.value("host", std::string());
    const bool here = host.empty() || host == this_host();
    if (!here || process_alive(pid))
      throw InputError(fmt::format(
          "the sweep directory '{}' is in use by another densa sweep (pid {} on {}; {})",
          dir.string(), pid, host.empty() ? "?" : host, file_.string()));
    std::cerr << fmt::format(
        "densa sweep: warning: taking over the stale lock {} (pid {} is gone)\n", file_.string(),
        pid);
    std::error_code ec;
    fs::remove(file_, ec);
  }
  throw InputError(fmt::format("cannot take the lock '{}'", file_.string()));
}

SweepLock::~SweepLock() {
  std::error_code ec;
  fs::remove(file_, ec);
}

void prepare_run_dir(const SweepRun& r, const fs::path& dir, bool rewrite) {
  const fs::path d = dir / r.dir;
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec)
    throw InputError(
        fmt::format("cannot create the run directory '{}': {}", d.string(), ec.message()));
  if (rewrite || !fs::exists(d / "config.toml"))
    io::write_text_file(d / "config.toml", r.config_toml);
}

}  // namespace densa::app
