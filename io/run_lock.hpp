// DIR/densa.lock: a run directory is written by one process at a time. The lock file holds
// JSON {"pid", "host", "started"} of its holder, and the holder keeps an exclusive flock(2) on it
// for as long as it lives, so the kernel releases the lock when the process dies, however it
// dies. A second writer is refused (InputError, exit 2) naming the holder. A lock file left by a
// holder that died (its flock gone; on this host, its pid no longer running) is taken over with
// a warning. Where the file system has no flock (ENOLCK), the pid on this host decides alone.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace densa::io {

class RunLock {
 public:
  // Takes DIR/densa.lock (DIR must exist); warnings go to `warn`.
  static RunLock acquire(const std::filesystem::path& dir, std::ostream& warn);

  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&&) = delete;
  RunLock(const RunLock&) = delete;
  ~RunLock();  // removes the file and releases the flock

  const std::filesystem::path& file() const { return file_; }

 private:
  RunLock(std::filesystem::path file, int fd) : file_(std::move(file)), fd_(fd) {}
  std::filesystem::path file_;
  int fd_ = -1;
};

// The lock file's name in DIR.
std::filesystem::path lock_file(const std::filesystem::path& dir);

// This host's name (gethostname).
std::string host_name();

}  // namespace densa::io
