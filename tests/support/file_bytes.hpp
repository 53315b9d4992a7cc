// A whole file's bytes, for tests that edit or compare files.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace densa::testing_support {

inline std::string slurp(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace densa::testing_support
