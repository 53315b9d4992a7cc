#include "engine/state/size_classes.hpp"

#include <fmt/format.h>

#include "engine/errors.hpp"

namespace densa::engine {

SizeClasses size_classes_of(const ParticleStore& p) {
  SizeClasses c;
  auto check = [](const char* what, int cls, double kept, double other) {
    if (other != kept)
      throw InputError(
          fmt::format("particles of size class {} have two {} ({} and {}): one value per class",
                      cls, what, kept, other));
  };
  for (std::size_t k = 0; k < p.size(); ++k) {
    const int cls = p.type[k] & 1;
    if (!c.present[cls]) {
      c.present[cls] = true;
      c.radius[cls] = p.radius[k];
      c.mass[cls] = p.mass[k];
      c.inertia[cls] = p.inertia[k];
      continue;
    }
    check("radii", cls, c.radius[cls], p.radius[k]);
    check("masses", cls, c.mass[cls], p.mass[k]);
    check("moments of inertia", cls, c.inertia[cls], p.inertia[k]);
  }
  return c;
}

}  // namespace densa::engine
