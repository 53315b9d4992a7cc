// Small hand-built systems for the physics tests.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "engine/simulation.hpp"

namespace densa::testing_support {

using engine::Vec3;

struct Sphere {
  Vec3 position;
  double radius = 1.0;
  Vec3 velocity{};
  Vec3 omega{};
  Vec3 external_force{};
};

// per_side³ unit spheres at rest on a simple cubic lattice of the given spacing, from
// (spacing/2, spacing/2, spacing/2).
inline std::vector<Sphere> cubic_lattice(int per_side, double spacing) {
  std::vector<Sphere> s;
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j)
      for (int k = 0; k < per_side; ++k) {
        Sphere sp;
        sp.position = {(i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing};
        s.push_back(sp);
      }
  return s;
}

inline engine::ParticleStore make_store(const std::vector<Sphere>& spheres, double density) {
  engine::ParticleStore s;
  s.resize(spheres.size());
  double a_min = 1e300;
  for (const auto& sp : spheres) a_min = std::min(a_min, sp.radius);
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const auto& sp = spheres[i];
    s.position[i] = sp.position;
    s.velocity[i] = sp.velocity;
    s.omega[i] = sp.omega;
    s.external_force[i] = sp.external_force;
    s.radius[i] = sp.radius;
    s.mass[i] = 4.0 / 3.0 * M_PI * density * std::pow(sp.radius, 3);
    s.inertia[i] = 0.4 * s.mass[i] * sp.radius * sp.radius;
    s.id[i] = static_cast<std::int64_t>(i);
    s.type[i] = sp.radius > a_min ? 1 : 0;
  }
  return s;
}

// A simulation of the given spheres in a box of side L; forces evaluated, ready to step.
inline std::unique_ptr<engine::Simulation> make_sim(const engine::Parameters& p,
                                                    const std::vector<Sphere>& spheres, double L) {
  auto sim = std::make_unique<engine::Simulation>(p, make_store(spheres, p.system.density), L);
  sim->refresh();
  return sim;
}

}  // namespace densa::testing_support
