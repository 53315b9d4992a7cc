// Shared by the sweep tests: small sweep files, starting `densa sweep` in the background, reading
// the CSV of `densa collect`, and what the built densa supports of the run-directory contract.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/cli_helpers.hpp"

namespace densa::testing_support {

inline void write_text(const std::filesystem::path& f, const std::string& text) {
  std::filesystem::create_directories(f.parent_path());
  std::ofstream(f) << text;
}

// A base config of small, fast runs: N = 100, 2e4 steps per unit strain.
inline std::string small_base(double strain, double checkpoint_every = 0.05) {
  return "[system]\nn = 100\nphi = 0.5\n[shear]\nrate = 0.01\nstrain = " + std::to_string(strain) +
         "\n[output]\nthermo_every = 0.01\ncheckpoint_every = " + std::to_string(checkpoint_every) +
         "\n[analysis]\ncorrelation_every = 0.0\n";
}

// A CSV table: the header's names and the rows' cells.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  const std::string& at(std::size_t row, const std::string& name) const {
    return rows.at(row).at(col(name));
  }
};

inline Table parse_csv(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    if (first) {
      t.header = cells;
      first = false;
    } else {
      t.rows.push_back(cells);
    }
  }
  return t;
}

// `densa ARGS...` in the background (stdout and stderr to `log`); returns its pid.
inline pid_t start_densa(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> argv = {DENSA_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      ::dup2(::fileno(f), 1);
      ::dup2(::fileno(f), 2);
    }
    std::vector<char*> c;
    for (auto& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    ::execv(c[0], c.data());
    ::_exit(127);
  }
  return pid;
}

// Waits until `pred` holds, up to `seconds`.
template <class Pred>
bool wait_for(Pred pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

// The processes whose working directory is `dir` (the runs a sweep started there).
inline std::vector<pid_t> processes_in(const std::filesystem::path& dir) {
  std::vector<pid_t> out;
  std::error_code ec;
  const auto target = std::filesystem::canonical(dir, ec);
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code ec2;
    const auto cwd = std::filesystem::read_symlink(e.path() / "cwd", ec2);
    if (!ec2 && cwd == target) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

// Whether `densa run` has the run-directory contract's --overwrite (the sweep starts a run over
// with it).
inline bool densa_run_has_overwrite() {
  static const bool has = run_densa("run --help").output.find("--overwrite") != std::string::npos;
  return has;
}

}  // namespace densa::testing_support
