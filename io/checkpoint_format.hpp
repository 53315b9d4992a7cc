// The byte-level primitives of checkpoint.bin (layout: io/checkpoint.hpp): the header's
// constants, the payload writer (streamed and hashed on the way) and the payload reader (every
// length checked against the bytes left before anything is allocated for it). The header's
// physics hash of each format version, checkpoint_physics_hash, is defined here too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/parallel/huge_pages.hpp"
#include "io/config.hpp"

namespace densa::io {

inline constexpr char kCheckpointMagic[8] = {'D', 'E', 'N', 'S', 'A', 'C', 'K', 'P'};
inline constexpr std::uint32_t kCheckpointEndianMark = 0x01020304;
// magic, format version, endianness mark, physics hash, payload bytes, payload checksum
inline constexpr std::size_t kCheckpointHeaderBytes = 8 + 4 + 4 + 8 + 8 + 8;
inline constexpr std::size_t kCheckpointChunkBytes = std::size_t{1} << 20;

// Streams the payload to a file descriptor through a 1 MiB buffer, hashing it on the way: a
// checkpoint of 10^6 particles (~370 MB) never exists in memory as a second copy.
class CheckpointWriter {
 public:
  CheckpointWriter(int fd, std::string file);
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) bytes(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& s);
  // Writes what is buffered.
  void flush();
  std::uint64_t size() const { return size_; }
  std::uint64_t checksum() const { return hash_; }
  // Writes `n` bytes straight to the file, outside the payload (neither counted nor hashed).
  void write_all(const char* data, std::size_t n);

 private:
  void bytes(const char* data, std::size_t n);
  int fd_;
  std::string file_;
  std::vector<char> buf_;
  std::uint64_t hash_ = kFnv1aOffset;
  std::uint64_t size_ = 0;
};

// Parses the payload straight from the file (after its checksum was verified), so the only
// large allocations are the arrays themselves; a length is checked against the bytes left
// before anything is allocated for it.
class CheckpointReader {
 public:
  CheckpointReader(std::istream& in, std::uint64_t size, std::string file);
  template <class T>
  T get() {
    T v;
    read(reinterpret_cast<char*>(&v), sizeof(T));
    return v;
  }
  template <class T>
  std::vector<T> get_vector(std::uint64_t expected_max) {
    const auto n = get<std::uint64_t>();
    if (n > expected_max) corrupt("array length out of range");
    if (n > left_ / sizeof(T)) corrupt("unexpected end of data");
    std::vector<T> v;
    engine::resize_on_huge_pages(v, n);
    if (n) read(reinterpret_cast<char*>(v.data()), n * sizeof(T));
    return v;
  }
  std::string get_string();
  bool done() const { return left_ == 0; }
  // Throws InputError "checkpoint 'FILE' is corrupted: WHAT".
  [[noreturn]] void corrupt(const std::string& what) const;

 private:
  void read(char* out, std::uint64_t n);
  std::istream& in_;
  std::uint64_t left_;
  std::string file_;
};

}  // namespace densa::io
