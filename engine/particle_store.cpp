#include "engine/particle_store.hpp"

namespace densa::engine {

namespace {
template <class T>
void permute_field(std::vector<T>& field, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = field[order[k]];
  field.swap(out);
}
}  // namespace

void ParticleStore::resize(std::size_t n) {
  position.resize(n);
  velocity.resize(n);
  omega.resize(n);
  force.resize(n);
  torque.resize(n);
  displacement.resize(n);
  external_force.resize(n);
  radius.resize(n);
  mass.resize(n);
  inertia.resize(n);
  id.resize(n);
  type.resize(n);
  active.resize(n);
  tumble.resize(n);
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  permute_field(position, order);
  permute_field(velocity, order);
  permute_field(omega, order);
  permute_field(force, order);
  permute_field(torque, order);
  permute_field(displacement, order);
  permute_field(external_force, order);
  permute_field(radius, order);
  permute_field(mass, order);
  permute_field(inertia, order);
  permute_field(id, order);
  permute_field(type, order);
  permute_field(active, order);
  permute_field(tumble, order);
}

}  // namespace densa::engine
