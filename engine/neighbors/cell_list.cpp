#include "engine/neighbors/cell_list.hpp"

#include "engine/neighbors/counting_sort.hpp"
#include "engine/parallel/parallel.hpp"

namespace densa::engine {

void CellList::build(const std::vector<Vec3>& position, const LeesEdwardsBox& box,
                     double min_cell_size) {
  const double L = box.length();
  nc_ = static_cast<int>(std::floor(L / min_cell_size));
  if (nc_ < 3) nc_ = 1;
  cell_size_ = L / nc_;
  length_ = L;
  const std::size_t n = position.size();
  const std::size_t ncells = static_cast<std::size_t>(nc_) * nc_ * nc_;
  cell_index_.resize(n);
  bool in_box = true;
#pragma omp parallel for schedule(static) reduction(&& : in_box) if (opens_team(n))
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& r = position[i];
    in_box = in_box && r.x >= 0.0 && r.x < L && r.y >= 0.0 && r.y < L && r.z >= 0.0 && r.z < L;
    cell_index_[i] = nc_ == 1 ? 0 : cell_of(r);
  }
  all_in_box_ = in_box;
  counting_sort(
      n, ncells, n,
      [&](std::size_t i, auto&& sink) { sink(cell_index_[i], static_cast<std::uint32_t>(i)); },
      start_, sorted_, sort_rows_);
}

}  // namespace densa::engine
