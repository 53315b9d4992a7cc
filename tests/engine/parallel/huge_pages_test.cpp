// engine/parallel/huge_pages.hpp: the arrays keep their contents, the advice covers exactly the
// whole 2 MiB blocks inside the array, and (where THP is on) such an array gets huge pages.
#include "engine/parallel/huge_pages.hpp"

#include <gtest/gtest.h>
#include <sys/mman.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace {

using densa::engine::advise_huge_pages;
using densa::engine::assign_on_huge_pages;
using densa::engine::resize_on_huge_pages;

constexpr std::uintptr_t kMiB = std::uintptr_t{1} << 20;

struct Mapping {
  std::uintptr_t begin = 0, end = 0;
  bool advised = false;      // VmFlags "hg": MADV_HUGEPAGE
  std::size_t huge_kib = 0;  // AnonHugePages
};

// The mappings of this process from /proc/self/smaps that overlap [from, to).
std::vector<Mapping> mappings_in(std::uintptr_t from, std::uintptr_t to) {
  std::ifstream smaps("/proc/self/smaps");
  std::vector<Mapping> out;
  std::string line;
  Mapping* current = nullptr;
  while (std::getline(smaps, line)) {
    std::uintptr_t b = 0, e = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> b >> dash >> e && dash == '-') {
      current = nullptr;
      if (b < to && e > from) {
        out.push_back({b, e});
        current = &out.back();
      }
      continue;
    }
    if (!current) continue;
    if (line.rfind("AnonHugePages:", 0) == 0) {
      current->huge_kib = std::stoul(line.substr(14));
    } else if (line.rfind("VmFlags:", 0) == 0) {
      current->advised = (line + " ").find(" hg ") != std::string::npos;
    }
  }
  return out;
}

std::string thp_mode() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s;
  std::getline(f, s);
  return s;
}

TEST(HugePages, ResizeAndAssignKeepTheContract) {
  std::vector<double> v(1000);
  std::iota(v.begin(), v.end(), 1.0);
  const std::size_t n = 3'000'000;  // 24 MB: several whole 2 MiB blocks
  resize_on_huge_pages(v, n);
  ASSERT_EQ(v.size(), n);
  for (std::size_t k = 0; k < 1000; ++k) ASSERT_EQ(v[k], static_cast<double>(k + 1));
  for (std::size_t k = 1000; k < n; ++k) ASSERT_EQ(v[k], 0.0);
  resize_on_huge_pages(v, 10);  // shrinking keeps the first elements
  ASSERT_EQ(v.size(), 10u);
  EXPECT_EQ(v[9], 10.0);
  assign_on_huge_pages(v, n, 2.5);
  ASSERT_EQ(v.size(), n);
  for (double x : v) ASSERT_EQ(x, 2.5);
  assign_on_huge_pages(v, 7, -1.0);
  ASSERT_EQ(v.size(), 7u);
  for (double x : v) ASSERT_EQ(x, -1.0);
}

TEST(HugePages, AdviceCoversTheWholeBlocksInsideTheRangeAndNothingElse) {
  // A 16 MiB mapping; advise [base + 1 MiB + 100, base + 9 MiB + 100): the whole 2 MiB blocks
  // inside it, and no byte outside it, must come out as one advised mapping.
  const std::size_t size = 16 * kMiB;
  void* p = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(p, MAP_FAILED);
  const auto base = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t from = base + kMiB + 100, to = from + 8 * kMiB;
  advise_huge_pages(reinterpret_cast<void*>(from), to - from);
  const std::uintptr_t first = (from + 2 * kMiB - 1) / (2 * kMiB) * (2 * kMiB);
  const std::uintptr_t last = to / (2 * kMiB) * (2 * kMiB);
  std::vector<Mapping> advised;
  for (const Mapping& m : mappings_in(base, base + size))
    if (m.advised) advised.push_back(m);
  if (thp_mode().empty()) {
    EXPECT_TRUE(advised.empty());  // no THP in this kernel: nothing can be advised
  } else {
    ASSERT_EQ(advised.size(), 1u);
    EXPECT_EQ(advised[0].begin, first);
    EXPECT_EQ(advised[0].end, last);
  }
  munmap(p, size);
}

TEST(HugePages, AnAdvisedArrayGetsHugePagesWhereTheKernelGivesThem) {
  const std::string mode = thp_mode();
  if (mode.find("[always]") == std::string::npos && mode.find("[madvise]") == std::string::npos)
    GTEST_SKIP() << "transparent huge pages are off here (" << mode << ")";
  std::vector<std::uint64_t> v;
  resize_on_huge_pages(v, 8 * 4 * kMiB / sizeof(std::uint64_t));  // 32 MiB, written
  const auto at = reinterpret_cast<std::uintptr_t>(v.data());
  std::size_t huge_kib = 0;
  for (const Mapping& m : mappings_in(at, at + v.size() * sizeof(std::uint64_t)))
    huge_kib += m.huge_kib;
  EXPECT_GT(huge_kib, 0u) << "THP mode " << mode;
}

// A large array freed and allocated again is again its own mapping (so freeing it gives its pages
// back), where glibc by default would have raised its threshold above it at the first free and
// served the second from the heap.
// (Under ASan or TSan malloc is the sanitizer's, which glibc's settings do not reach.)
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define DENSA_SANITIZER_MALLOC 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define DENSA_SANITIZER_MALLOC 1
#endif
TEST(HugePages, LargeAllocationsStayMappingsAfterAFree) {
#if defined(__GLIBC__) && !defined(DENSA_SANITIZER_MALLOC)
  densa::engine::map_large_allocations();
  constexpr std::size_t kBytes = 3 * kMiB;
  void* first = std::malloc(kBytes);
  ASSERT_NE(first, nullptr);
  static_cast<volatile char*>(first)[0] = 1;
  std::free(first);
  const std::size_t mapped_before = mallinfo2().hblks;
  void* second = std::malloc(kBytes);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(mallinfo2().hblks, mapped_before + 1);
  std::free(second);
  EXPECT_EQ(mallinfo2().hblks, mapped_before);
#else
  GTEST_SKIP() << "malloc is not glibc's here";
#endif
}

}  // namespace
