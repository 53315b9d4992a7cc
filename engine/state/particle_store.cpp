#include "engine/state/particle_store.hpp"

#include "engine/parallel/huge_pages.hpp"

namespace densa::engine {

namespace {
template <class T>
void permute_field(std::vector<T>& field, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  resize_on_huge_pages(out, field.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = field[order[k]];
  field.swap(out);
}
}  // namespace

void ParticleStore::resize(std::size_t n) {
  resize_on_huge_pages(position, n);
  resize_on_huge_pages(velocity, n);
  resize_on_huge_pages(omega, n);
  resize_on_huge_pages(force, n);
  resize_on_huge_pages(torque, n);
  resize_on_huge_pages(displacement, n);
  resize_on_huge_pages(nonaffine_before_build, n);
  resize_on_huge_pages(image, n);
  resize_on_huge_pages(external_force, n);
  resize_on_huge_pages(radius, n);
  resize_on_huge_pages(mass, n);
  resize_on_huge_pages(inertia, n);
  resize_on_huge_pages(id, n);
  resize_on_huge_pages(type, n);
  resize_on_huge_pages(active, n);
  resize_on_huge_pages(tumble, n);
  resize_on_huge_pages(run_origin, n);
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  permute_field(position, order);
  permute_field(velocity, order);
  permute_field(omega, order);
  permute_field(force, order);
  permute_field(torque, order);
  permute_field(displacement, order);
  permute_field(nonaffine_before_build, order);
  permute_field(image, order);
  permute_field(external_force, order);
  permute_field(radius, order);
  permute_field(mass, order);
  permute_field(inertia, order);
  permute_field(id, order);
  permute_field(type, order);
  permute_field(active, order);
  permute_field(tumble, order);
  permute_field(run_origin, order);
}

}  // namespace densa::engine
