// Cell list by counting sort (as in Cabana): count particles per cell, exclusive scan, fill.
// No atomics; the order inside a cell is the particle index order, so the result is the same
// whatever the thread count. Handles the Lees–Edwards images: for a neighbour row across the y
// boundary the x range of cells is taken around the particle's x shifted by the offset.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/state/lees_edwards_box.hpp"
#include "engine/vec3.hpp"

namespace densa::engine {

class CellList {
 public:
  // Cells of side >= min_cell_size. Fewer than 3 cells per side: every particle is the
  // neighbour candidate of every other (brute force), still correct.
  void build(const std::vector<Vec3>& position, const LeesEdwardsBox& box, double min_cell_size);

  int cells_per_side() const { return nc_; }
  bool brute_force() const { return nc_ < 3; }
  // Whether every position was inside the box, [0, L)^3, at the build (the engine keeps them
  // there: LeesEdwardsBox::wrap). candidate_runs needs it; for_each_candidate takes each
  // candidate's minimum image and tolerates x and z outside the box (not y under shear: its
  // row's offset follows the cell).
  bool all_in_box() const { return all_in_box_; }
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

  // The 27 cells around ri as runs of contiguous cells: along z the three cells of each of the
  // 9 (x, y) rows are neighbours in sorted() unless z wraps (then 2 runs), in the order of
  // for_each_candidate. A run holds sorted()[from, to), particle indices lowest .. highest, and
  // its particles' image next to ri: r_i - r_j(image) = r_i - r_j, then y -= y_image L,
  // x -= y_image offset, x -= x_image L, z -= z_image L, the operations of
  // LeesEdwardsBox::minimum_image, so the same bits for the same image (which it is for every
  // particle within a cell's side of ri). Needs all_in_box() (each particle then lies in its
  // cell: a coordinate that rounds up to L / side goes to the last cell). Keeps the nonempty runs
  // for which visit_run(lowest, highest) is true, at most kMaxRuns; returns how many, and adds
  // their particles to `candidates`. Not for brute_force().
  struct CandidateRun {
    std::uint32_t from, to, lowest, highest;
    double y_shift, x_offset, x_shift, z_shift;
  };
  static constexpr std::size_t kMaxRuns = 18;
  template <class VisitRun>
  std::size_t candidate_runs(const Vec3& ri, const LeesEdwardsBox& box, VisitRun&& visit_run,
                             CandidateRun* runs, std::size_t& candidates) const;

 private:
  int wrap_index(int c) const { return ((c % nc_) + nc_) % nc_; }
  // c in [-nc_, 2 nc_), as a neighbour's coordinate is: no division (wrap_index's two for each
  // of the 27 cells take 18 % of a neighbour search: perf record of densa_microbench
  // --benchmark_filter=BM_NeighborRebuild).
  int wrap_near(int c) const { return c < 0 ? c + nc_ : (c >= nc_ ? c - nc_ : c); }
  // c as wrapped + image * nc_ (wrapped in [0, nc_)): the image by comparisons for c in
  // [-nc_, 2 nc_), as a neighbour's raw coordinate is, by division otherwise.
  int image_of(int c, int& wrapped) const {
    if (c >= -nc_ && c < 2 * nc_) {
      wrapped = wrap_near(c);
      return c < 0 ? -1 : (c >= nc_ ? 1 : 0);
    }
    wrapped = wrap_index(c);
    return (c - wrapped) / nc_;
  }
  int coord(double x) const;
  // floor(x / side) for x in [0, L), the last cell where x / side rounds up to nc_.
  int coord_in_box(double x) const {
    const int c = static_cast<int>(std::floor(x / cell_size_));
    return c < nc_ ? c : nc_ - 1;
  }

  int nc_ = 0;
  double cell_size_ = 0.0, length_ = 0.0;
  bool all_in_box_ = true;
  std::vector<std::uint32_t> cell_index_;
  std::vector<std::uint32_t> start_;
  std::vector<std::uint32_t> sorted_;
  std::vector<std::uint32_t> sort_rows_;  // counting_sort's rows, kept between builds
};

// In the box, the cell x lies in (coord_in_box); outside it, wrapped.
inline int CellList::coord(double x) const {
  if (x >= 0.0 && x < length_) return coord_in_box(x);
  return wrap_index(static_cast<int>(std::floor(x / cell_size_)));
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

template <class VisitRun>
std::size_t CellList::candidate_runs(const Vec3& ri, const LeesEdwardsBox& box,
                                     VisitRun&& visit_run, CandidateRun* runs,
                                     std::size_t& candidates) const {
  const double L = box.length();
  // The image of a neighbour cell follows from how far its raw coordinate lies outside [0, nc).
  const int cy = coord_in_box(ri.y), cz = coord_in_box(ri.z);
  std::size_t count = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    int ny = 0;
    const double y_image = image_of(cy + dy, ny);
    // Row below the box bottom holds images displaced by -offset: their x near ri.x + offset.
    const double xs = ri.x - y_image * box.offset();
    const int cx = static_cast<int>(std::floor(xs / cell_size_));
    for (int dx = -1; dx <= 1; ++dx) {
      int nx = 0;
      const double x_image = image_of(cx + dx, nx);
      const std::size_t row = static_cast<std::size_t>((nx * nc_ + ny) * nc_);
      for (int z = cz - 1; z <= cz + 1;) {
        int nz = 0;
        const double z_image = image_of(z, nz);
        const int last = std::min(cz + 1, z + (nc_ - 1 - nz));  // the run ends where z wraps
        const std::size_t c0 = row + static_cast<std::size_t>(nz),
                          c1 = c0 + static_cast<std::size_t>(last - z) + 1;
        z = last + 1;
        const std::uint32_t from = start_[c0], to = start_[c1];
        if (from == to) continue;
        // A cell holds its particles in increasing index order: its first and last bound it.
        std::uint32_t lowest = ~std::uint32_t{0}, highest = 0;
        for (std::size_t c = c0; c < c1; ++c) {
          const std::uint32_t a = start_[c], b = start_[c + 1];
          if (a == b) continue;
          lowest = std::min(lowest, sorted_[a]);
          highest = std::max(highest, sorted_[b - 1]);
        }
        if (!visit_run(lowest, highest)) continue;
        runs[count++] = CandidateRun{from,        to,          lowest,
                                     highest,     y_image * L, y_image * box.offset(),
                                     x_image * L, z_image * L};
        candidates += to - from;
      }
    }
  }
  return count;
}

}  // namespace densa::engine
