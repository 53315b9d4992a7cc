#include "engine/cell_list.hpp"

#include "engine/counting_sort.hpp"
#include "engine/parallel.hpp"

namespace densa::engine {

void CellList::build(const std::vector<Vec3>& position, const LeesEdwardsBox& box,
                     double min_cell_size) {
  const double L = box.length();
  nc_ = static_cast<int>(std::floor(L / min_cell_size));
  if (nc_ < 3) nc_ = 1;
  cell_size_ = L / nc_;
  const std::size_t n = position.size();
  const std::size_t ncells = static_cast<std::size_t>(nc_) * nc_ * nc_;
  cell_index_.resize(n);
#pragma omp parallel for schedule(static) if (opens_team(n))
  for (std::size_t i = 0; i < n; ++i) cell_index_[i] = nc_ == 1 ? 0 : cell_of(position[i]);
  counting_sort(
      n, ncells, n,
      [&](std::size_t i, auto&& sink) { sink(cell_index_[i], static_cast<std::uint32_t>(i)); },
      start_, sorted_);
}

}  // namespace densa::engine
