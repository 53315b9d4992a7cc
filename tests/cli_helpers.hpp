// Running the built `densa` program from a test, and reading back what it wrote.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace densa::testing_support {

inline std::string read_file(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CliResult {
  int code = -1;       // exit code (-1 if it did not exit normally)
  std::string output;  // stdout and stderr
};

// Runs `densa ARGS` through the shell (ARGS may use shell quoting).
inline CliResult run_densa(const std::string& args) {
  const auto log = std::filesystem::path(::testing::TempDir()) / "densa_cli_output.txt";
  const std::string cmd = std::string(DENSA_BINARY) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_file(log);
  return r;
}

}  // namespace densa::testing_support
