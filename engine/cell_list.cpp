#include "engine/cell_list.hpp"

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
  start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_index_[i] = nc_ == 1 ? 0 : cell_of(position[i]);
    ++start_[cell_index_[i] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) start_[c + 1] += start_[c];
  sorted_.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    sorted_[fill[cell_index_[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace densa::engine
