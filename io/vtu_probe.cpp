#include "io/vtu_probe.hpp"

#include <vtkNew.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <thread>

namespace densa::io {

VtuProbe probe_vtu(const std::filesystem::path& file, std::chrono::milliseconds limit) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return VtuProbe::parses;
  if (pid == 0) {
    // A crash ends the child at once, without a core file. densa installs no signal handlers,
    // but a host may have (a sanitizer, libFuzzer): theirs printed a symbolised report and
    // wrote files from the child, which took the fuzzer's probes 0.7-1.4 s, either side of
    // the limit (docs/reliability.md, #8g).
    for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
    const rlimit no_core{0, 0};
    setrlimit(RLIMIT_CORE, &no_core);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
    }
    // The child ends here whatever VTK does: an exception out of the parser (std::length_error
    // on some files) must not unwind into the parent's code and run it in this process.
    int code = 0;
    try {
      vtkNew<vtkXMLUnstructuredGridReader> reader;
      reader->SetFileName(file.c_str());
      reader->Update();
    } catch (...) {
      code = 1;
    }
    _exit(code);  // no destructors, no atexit handlers of the parent's state
  }
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid)
      return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? VtuProbe::parses : VtuProbe::crashes;
    if (done < 0) return VtuProbe::parses;  // not our child any more (a SIGCHLD handler took it)
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return VtuProbe::too_slow;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::chrono::milliseconds vtu_probe_limit(std::uintmax_t bytes) {
  return std::chrono::milliseconds(1000 + bytes / 1000);
}

}  // namespace densa::io
