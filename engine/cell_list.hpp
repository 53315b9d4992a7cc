// Cell list by counting sort (STYLE: Cabana): count particles per cell, exclusive scan, fill.
// No atomics; the order inside a cell is the particle index order, so the result is the same
// whatever the thread count. Handles the Lees–Edwards images: for a neighbour row across the y
// boundary the x range of cells is taken around the particle's x shifted by the offset.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/lees_edwards_box.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

class CellList {
 public:
  // Cells of side >= min_cell_size. Fewer than 3 cells per side: every particle is the
  // neighbour candidate of every other (brute force), still correct.
  void build(const std::vector<Vec3>& position, const LeesEdwardsBox& box, double min_cell_size);

  int cells_per_side() const { return nc_; }
  bool brute_force() const { return nc_ < 3; }
  std::uint32_t cell_of(const Vec3& r) const;
  const std::vector<std::uint32_t>& cell_index() const { return cell_index_; }
  // Particles sorted by cell: cell c holds sorted_[start_[c] .. start_[c+1]).
  const std::vector<std::uint32_t>& sorted() const { return sorted_; }

  // Calls fn(j) for every particle j in the 27 cells around i (Lees–Edwards aware); each
  // candidate appears once. The caller checks the distance with the box's minimum image.
  template <class Fn>
  void for_each_candidate(const Vec3& ri, const LeesEdwardsBox& box, Fn&& fn) const {
    for_each_candidate(
        ri, box, [](std::uint32_t, std::uint32_t) { return true; }, fn);
  }
  // The same, skipping each cell for which visit_cell(lowest, highest) is false: a cell holds
  // its particles in increasing index order, so those two bound every index in it (the caller
  // skips a cell none of whose particles it would take; the candidates come in the same order).
  template <class VisitCell, class Fn>
  void for_each_candidate(const Vec3& ri, const LeesEdwardsBox& box, VisitCell&& visit_cell,
                          Fn&& fn) const;

 private:
  int wrap_index(int c) const { return ((c % nc_) + nc_) % nc_; }
  // c in [-nc_, 2 nc_), as a neighbour's coordinate is: no division (two of them for each of the
  // 27 cells were 18 % of a neighbour search, nineteenth session).
  int wrap_near(int c) const { return c < 0 ? c + nc_ : (c >= nc_ ? c - nc_ : c); }
  int coord(double x) const;

  int nc_ = 0;
  double cell_size_ = 0.0;
  std::vector<std::uint32_t> cell_index_;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> sorted_;
};

inline int CellList::coord(double x) const {
  int c = static_cast<int>(std::floor(x / cell_size_));
  return wrap_index(c);
}

inline std::uint32_t CellList::cell_of(const Vec3& r) const {
  return static_cast<std::uint32_t>((coord(r.x) * nc_ + coord(r.y)) * nc_ + coord(r.z));
}

template <class VisitCell, class Fn>
void CellList::for_each_candidate(const Vec3& ri, const LeesEdwardsBox& box, VisitCell&& visit_cell,
                                  Fn&& fn) const {
  if (brute_force()) {
    for (std::uint32_t j : sorted_) fn(j);
    return;
  }
  const int cy = static_cast<int>(std::floor(ri.y / cell_size_));
  const int cz = coord(ri.z);
  const int nz[3] = {wrap_near(cz - 1), cz, wrap_near(cz + 1)};
  for (int dy = -1; dy <= 1; ++dy) {
    int ny = cy + dy;
    // Row below the box bottom holds images displaced by -offset: their x near ri.x + offset.
    double xs = ri.x;
    if (ny < 0) {
      xs += box.offset();
    } else if (ny >= nc_) {
      xs -= box.offset();
    }
    ny = wrap_index(ny);
    const int cx = wrap_index(static_cast<int>(std::floor(xs / cell_size_)));
    for (int dx = -1; dx <= 1; ++dx) {
      const int nx = wrap_near(cx + dx);
      const std::size_t row = static_cast<std::size_t>((nx * nc_ + ny) * nc_);
      for (int z : nz) {
        const std::size_t c = row + static_cast<std::size_t>(z);
        const std::uint32_t from = start_[c], to = start_[c + 1];
        if (from == to || !visit_cell(sorted_[from], sorted_[to - 1])) continue;
        for (std::uint32_t k = from; k < to; ++k) fn(sorted_[k]);
      }
    }
  }
}

}  // namespace densa::engine
