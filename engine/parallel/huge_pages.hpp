// Transparent huge pages for the large per-particle and per-pair arrays (docs/performance.md,
// "Memory": +2.5 % on 2 threads at N = 10^6, neutral elsewhere). At 10^6 the state is
// about 950 MB and the pair pass gathers its partners from an x-layer of cells away, beyond
// the reach of the TLB's 4 KiB pages. Linux gives a huge page to an anonymous mapping that asks
// for it (madvise MADV_HUGEPAGE, which Debian's default THP mode "madvise" requires) when its
// 2 MiB-aligned block is first touched. So an array asks before its first write: reserve,
// advise, then fill.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace densa::engine {

// Advises the 2 MiB-aligned blocks that lie wholly inside [data, data + bytes) (none for a
// smaller range): no page outside the array is asked for, so the resident size does not grow.
// A hint: without THP (mode "never", another OS) nothing changes.
void advise_huge_pages(const void* data, std::size_t bytes);

// Makes every allocation of 128 KiB or more its own mapping, returned to the system when freed.
// By default glibc raises that threshold after the first such free (up to 32 MiB), and later
// large arrays then come from the heap, whose freed parts stay resident, the packing's and
// the rebuilds' temporaries among them: the peak RSS of /usr/bin/time -v densa bench full --set
// system.n=1000000 --threads 1 2 --steps 20 --warmup 5 is 944 308 KiB with this call and
// 1 021 392 without (docs/performance.md, "Memory"). Call once, at the start of the program. A
// no-op without glibc.
void map_large_allocations();

// Empty storage with room for `capacity` elements, the blocks of its first n advised.
template <class T>
std::vector<T> advised_storage(std::size_t capacity, std::size_t n) {
  std::vector<T> v;
  v.reserve(capacity);
  advise_huge_pages(v.data(), n * sizeof(T));
  return v;
}

// v.resize(n), with the new storage advised before it is written when the array must grow
// (growth by at least 2x, like std::vector's own, so that repeated small growths stay rare).
template <class T>
void resize_on_huge_pages(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) {
    std::vector<T> grown = advised_storage<T>(std::max(n, 2 * v.size()), n);
    grown.assign(v.begin(), v.end());
    v.swap(grown);
  }
  v.resize(n);
}

// v.assign(n, value), likewise.
template <class T>
void assign_on_huge_pages(std::vector<T>& v, std::size_t n, const T& value) {
  if (n > v.capacity()) v = advised_storage<T>(n, n);
  v.assign(n, value);
}

}  // namespace densa::engine
