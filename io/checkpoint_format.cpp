#include "io/checkpoint_format.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <utility>

#include "engine/errors.hpp"
#include "io/checkpoint.hpp"

namespace densa::io {

std::uint64_t checkpoint_physics_hash(const engine::Parameters& p, std::uint32_t version) {
  // Version 1 knew neither active.clock nor active.zero_net_force, versions 1 and 2 neither the
  // repulsion nor the friction model (their configs parse with these keys at their defaults, the
  // physics they ran).
  const std::vector<std::string> repulsion = {"repulsion.force", "repulsion.length",
                                              "repulsion.cutoff", "contact.friction_model",
                                              "contact.critical_load"};
  if (version == 1) {
    std::vector<std::string> absent = {"active.clock", "active.zero_net_force"};
    absent.insert(absent.end(), repulsion.begin(), repulsion.end());
    return physics_hash(p, absent);
  }
  if (version == 2) return physics_hash(p, repulsion);
  return physics_hash(p);
}

CheckpointWriter::CheckpointWriter(int fd, std::string file) : fd_(fd), file_(std::move(file)) {
  buf_.reserve(kCheckpointChunkBytes);
}

void CheckpointWriter::put_string(const std::string& s) {
  put<std::uint64_t>(s.size());
  bytes(s.data(), s.size());
}

void CheckpointWriter::flush() {
  write_all(buf_.data(), buf_.size());
  buf_.clear();
}

void CheckpointWriter::write_all(const char* data, std::size_t n) {
  std::size_t done = 0;
  while (done < n) {
    const ssize_t k = ::write(fd_, data + done, n - done);
    if (k <= 0) throw InputError(fmt::format("write failed for '{}'", file_));
    done += static_cast<std::size_t>(k);
  }
}

void CheckpointWriter::bytes(const char* data, std::size_t n) {
  hash_ = fnv1a_update(hash_, data, n);
  size_ += n;
  while (n > 0) {
    const std::size_t take = std::min(n, kCheckpointChunkBytes - buf_.size());
    buf_.insert(buf_.end(), data, data + take);
    data += take;
    n -= take;
    if (buf_.size() == kCheckpointChunkBytes) flush();
  }
}

CheckpointReader::CheckpointReader(std::istream& in, std::uint64_t size, std::string file)
    : in_(in), left_(size), file_(std::move(file)) {}

std::string CheckpointReader::get_string() {
  const auto n = get<std::uint64_t>();
  if (n > left_) corrupt("unexpected end of data");
  std::string s(n, '\0');
  read(s.data(), n);
  return s;
}

void CheckpointReader::corrupt(const std::string& what) const {
  throw InputError(fmt::format("checkpoint '{}' is corrupted: {}", file_, what));
}

void CheckpointReader::read(char* out, std::uint64_t n) {
  if (n > left_) corrupt("unexpected end of data");
  in_.read(out, static_cast<std::streamsize>(n));
  if (!in_) corrupt("unexpected end of data");
  left_ -= n;
}

}  // namespace densa::io
