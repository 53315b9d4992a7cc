// Running the built `densa` program from a test, and reading back what it wrote.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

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

// The argv of `densa ARGS...` (argv[0] the binary), for execv.
inline std::vector<char*> densa_argv(std::vector<std::string>& args) {
  static std::string binary = DENSA_BINARY;
  std::vector<char*> argv{binary.data()};
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return argv;
}

// Starts `densa ARGS...` in the background, its stdout and stderr into `log`; returns its pid.
inline pid_t spawn_densa(std::vector<std::string> args, const std::filesystem::path& log) {
  std::vector<char*> argv = densa_argv(args);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid` to end: its exit code, or 128 + the signal that ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Whether child `pid` has ended (it is not reaped: wait_for still gives its code).
inline bool has_ended(pid_t pid) {
  siginfo_t info{};
  return ::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == pid;
}

// Polls `ready` every 10 ms for up to `seconds`; whether it became true.
inline bool wait_until(const std::function<bool()>& ready, double seconds = 300.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return ready();
}

// The number of lines of a file (0 if it does not exist).
inline int line_count(const std::filesystem::path& f) {
  std::ifstream in(f);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// Runs `densa ARGS...` with a pseudo-terminal as its stdin, stdout and stderr (as in an
// interactive shell): what it wrote to the terminal, byte for byte, and its exit code.
inline CliResult run_densa_on_a_terminal(std::vector<std::string> args) {
  std::vector<char*> argv = densa_argv(args);
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  CliResult r;
  if (pid < 0) return r;
  char buf[4096];
  for (;;) {
    const ssize_t k = ::read(master, buf, sizeof buf);
    if (k > 0) {
      r.output.append(buf, static_cast<std::size_t>(k));
    } else if (k < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child has closed the terminal
    }
  }
  ::close(master);
  r.code = wait_for(pid);
  return r;
}

}  // namespace densa::testing_support
