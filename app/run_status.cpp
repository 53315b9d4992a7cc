#include "app/run_status.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <ctime>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/checkpoint.hpp"
#include "io/run_directory.hpp"
#include "io/summary.hpp"

namespace densa::app {

namespace fs = std::filesystem;

const char* run_state_name(RunState s) {
  switch (s) {
    case RunState::not_started:
      return "not started";
    case RunState::running:
      return "running";
    case RunState::interrupted:
      return "interrupted";
    case RunState::failed:
      return "failed";
    case RunState::done:
      return "done";
  }
  return "?";
}

bool process_alive(long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

std::string this_host() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "";
  return name;
}

std::optional<nlohmann::json> read_json(const fs::path& f) {
  std::ifstream in(f);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

double last_thermo_strain(const fs::path& dir) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::ifstream in(dir / "thermo.csv", std::ios::binary);
  std::string header;
  if (!in || !std::getline(in, header)) return nan;
  // The strain's column, from the header.
  std::size_t column = 0;
  {
    std::istringstream names(header);
    std::string name;
    while (std::getline(names, name, ',') && name != "strain") ++column;
    if (name != "strain") return nan;
  }
  in.clear();
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 65536);
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  // The last complete row: the text between the last two newlines.
  const auto end = tail.rfind('\n');
  if (end == std::string::npos || end == 0) return nan;
  const auto begin = tail.rfind('\n', end - 1);
  const std::size_t first = begin == std::string::npos ? 0 : begin + 1;
  const std::string row = tail.substr(first, end - first);
  if (row == header) return nan;  // the header alone
  std::istringstream cells(row);
  std::string cell;
  for (std::size_t k = 0; k <= column; ++k)
    if (!std::getline(cells, cell, ',')) return nan;
  char* stop = nullptr;
  const double v = std::strtod(cell.c_str(), &stop);
  return stop == cell.c_str() ? nan : v;
}

RunStatus inspect_run(const fs::path& dir) {
  RunStatus s;
  std::error_code ec;
  s.checkpoint = fs::is_regular_file(dir / "checkpoint.bin", ec) ||
                 fs::is_regular_file(io::previous_checkpoint_file(dir), ec);
  s.outputs = io::holds_run(dir);
  s.strain = last_thermo_strain(dir);

  if (const auto lock = read_json(dir / "densa.lock")) {
    const long pid = lock->value("pid", 0L);
    const std::string host = lock->value("host", std::string());
    if ((host.empty() || host == this_host()) ? process_alive(pid) : pid > 0) {
      s.state = RunState::running;
      s.other_host = !host.empty() && host != this_host();
      s.detail = fmt::format("pid {} on {}", pid, host.empty() ? this_host() : host);
      return s;
    }
  }
  std::string status;
  if (const auto summary = read_json(dir / "summary.json"))
    status = summary->value("status", std::string());
  if (status == "completed") {
    s.state = RunState::done;
    return s;
  }
  if (status.rfind("failed", 0) == 0) {
    s.state = RunState::failed;
    s.exit_code = 3;
    s.detail = status;
    return s;
  }
  if (const auto exit = read_json(dir / "exit.json")) {
    const int code = exit->value("code", -1);
    const int sig = exit->value("signal", 0);
    const bool stopped =
        code == 4 || sig == SIGTERM || sig == SIGINT || sig == SIGHUP || sig == SIGKILL;
    if (!stopped && (code > 0 || sig > 0)) {
      s.state = RunState::failed;
      s.exit_code = sig > 0 ? 128 + sig : code;
      s.detail = sig > 0 ? fmt::format("killed by signal {} ({})", sig, strsignal(sig))
                         : fmt::format("exit code {}", code);
      return s;
    }
  }
  if (status == "interrupted" || s.checkpoint || s.outputs) {
    s.state = RunState::interrupted;
    return s;
  }
  s.state = RunState::not_started;
  return s;
}

void record_exit(const fs::path& dir, int wait_status, const std::string& command, double seconds) {
  nlohmann::json j;
  j["command"] = command;
  j["seconds"] = seconds;
  if (WIFEXITED(wait_status)) j["code"] = WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) j["signal"] = WTERMSIG(wait_status);
  j["time"] = static_cast<long>(std::time(nullptr));
  io::write_text_file(dir / "exit.json", j.dump() + "\n");
}

void clear_exit(const fs::path& dir) {
  std::error_code ec;
  fs::remove(dir / "exit.json", ec);
}

}  // namespace densa::app
