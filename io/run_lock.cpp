#include "io/run_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>

#include "engine/errors.hpp"

namespace densa::io {

namespace fs = std::filesystem;

std::filesystem::path lock_file(const std::filesystem::path& dir) { return dir / "densa.lock"; }

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

std::string read_all(int fd) {
  std::string s;
  char buf[512];
  off_t at = 0;
  for (;;) {
    const ssize_t k = ::pread(fd, buf, sizeof buf, at);
    if (k <= 0) break;
    s.append(buf, static_cast<std::size_t>(k));
    at += k;
    if (s.size() > 65536) break;  // a lock file is a line of JSON
  }
  return s;
}

struct Holder {
  bool known = false;
  long long pid = 0;
  std::string host, started;
  std::string describe() const {
    if (!known) return "a process that has not yet said who it is";
    return fmt::format("pid {} on host {} (started {})", pid, host, started);
  }
};

Holder parse_holder(const std::string& text) {
  Holder h;
  try {
    const auto j = nlohmann::json::parse(text);
    h.pid = j.at("pid").get<long long>();
    h.host = j.at("host").get<std::string>();
    h.started = j.value("started", std::string("?"));
    h.known = true;
  } catch (const std::exception&) {
  }
  return h;
}

// Whether process `pid` runs on this host (kill(pid, 0) succeeds, or is refused for permission).
bool running_here(long long pid) {
  if (pid <= 0) return false;
  return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

RunLock RunLock::acquire(const std::filesystem::path& dir, std::ostream& warn) {
  const fs::path file = lock_file(dir);
  const std::string me = host_name();
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw InputError(
          fmt::format("cannot create the lock file '{}': {}", file.string(), std::strerror(errno)));
    bool have_flock = true;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        const Holder h = parse_holder(read_all(fd));
        ::close(fd);
        throw InputError(
            fmt::format("the run directory '{}' is being written by another densa: {} holds '{}'",
                        dir.string(), h.describe(), file.string()));
      }
      if (err != ENOLCK && err != EOPNOTSUPP && err != EINVAL) {
        ::close(fd);
        throw InputError(fmt::format("cannot lock '{}': {}", file.string(), std::strerror(err)));
      }
      have_flock = false;  // a file system without flock: the pid decides
    }
    // A holder that was releasing removed the file we opened: start again with the new one.
    struct stat opened {
    }, named{};
    if (::fstat(fd, &opened) != 0 || ::stat(file.c_str(), &named) != 0 ||
        opened.st_ino != named.st_ino || opened.st_dev != named.st_dev) {
      ::close(fd);
      continue;
    }
    const Holder h = parse_holder(read_all(fd));
    if (h.known) {
      const bool here = h.host == me;
      if (!have_flock && (!here || (running_here(h.pid) && h.pid != ::getpid()))) {
        ::close(fd);
        throw InputError(
            fmt::format("the run directory '{}' is being written by another densa: {} holds '{}'{}",
                        dir.string(), h.describe(), file.string(),
                        here ? "" : " (on another host: remove the file if that process is gone)"));
      }
      warn << fmt::format(
          "densa: warning: taking over the lock '{}' left by {}, which is no longer running\n",
          file.string(), h.describe());
      warn.flush();
    }
    const std::string text =
        nlohmann::json{
            {"pid", static_cast<long long>(::getpid())}, {"host", me}, {"started", utc_now()}}
            .dump() +
        "\n";
    if (::ftruncate(fd, 0) != 0 ||
        ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      const int err = errno;
      ::close(fd);
      throw InputError(
          fmt::format("cannot write the lock file '{}': {}", file.string(), std::strerror(err)));
    }
    ::fsync(fd);
    return RunLock(file, fd);
  }
  throw InputError(fmt::format("cannot take the lock '{}': it keeps changing", file.string()));
}

RunLock::RunLock(RunLock&& other) noexcept : file_(std::move(other.file_)), fd_(other.fd_) {
  other.fd_ = -1;
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  // Removed while still held: a process waiting on this file then sees it gone and starts over.
  struct stat held {
  }, named{};
  if (::fstat(fd_, &held) == 0 && ::stat(file_.c_str(), &named) == 0 &&
      held.st_ino == named.st_ino && held.st_dev == named.st_dev)
    ::unlink(file_.c_str());
  ::close(fd_);
}

}  // namespace densa::io
