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
