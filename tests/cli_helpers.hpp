// Running the built `densa` program from a test, and reading back what it wrote.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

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

// Runs `WRAPPER densa ARGS` through the shell (ARGS may use shell quoting), e.g. WRAPPER
// "taskset -c 0"; an empty WRAPPER runs densa itself.
inline CliResult run_densa_under(const std::string& wrapper, const std::string& args) {
  // One log per call: ctest runs tests as parallel processes sharing the temp dir.
  static int calls = 0;
  const auto log =
      std::filesystem::path(::testing::TempDir()) /
      ("densa_cli_output_" + std::to_string(::getpid()) + "_" + std::to_string(++calls) + ".txt");
  const std::string cmd = wrapper + (wrapper.empty() ? "" : " ") + std::string(DENSA_BINARY) + " " +
                          args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_file(log);
  std::filesystem::remove(log);
  return r;
}

// Runs `densa ARGS` through the shell (ARGS may use shell quoting).
inline CliResult run_densa(const std::string& args) { return run_densa_under("", args); }

}  // namespace densa::testing_support
