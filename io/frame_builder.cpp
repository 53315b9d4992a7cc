#include "io/frame_builder.hpp"

#include "engine/force_pass/pair_forces.hpp"
#include "engine/physics/pair_kernels.hpp"
#include "engine/state/lees_edwards_box.hpp"

namespace densa::io {

namespace {

Vec3d arr(const engine::Vec3& v) { return {v.x, v.y, v.z}; }

// Each particle's fields in the store's order; its active direction is zero for a passive
// particle or while the activity is off. The coordination numbers start at zero (add_pairs).
void add_particles(const engine::Simulation& sim, ParticleFrame& out) {
  const auto& p = sim.particles();
  const std::size_t n = p.size();
  out.position.resize(n);
  out.velocity.resize(n);
  out.nonaffine_velocity.resize(n);
  out.unwrapped.resize(n);
  out.nonaffine_displacement.resize(n);
  out.omega.resize(n);
  out.force.resize(n);
  out.torque.resize(n);
  out.active_direction.resize(n);
  out.radius.resize(n);
  out.id.resize(n);
  out.type.resize(n);
  out.active.resize(n);
  out.coordination.assign(n, 0);
  const double rate = sim.shear_rate();
  const auto& act = sim.activity();
  const bool on = act.on_at(sim.time());
  const double runs = act.runs_since_start(sim.time());
  for (std::size_t i = 0; i < n; ++i) {
    out.position[i] = arr(p.position[i]);
    out.velocity[i] = arr(p.velocity[i]);
    out.nonaffine_velocity[i] = arr(engine::nonaffine_velocity(p.velocity[i], p.position[i], rate));
    out.unwrapped[i] = arr(sim.box().unwrap(p.position[i], p.image[i]));
    out.nonaffine_displacement[i] = arr(p.nonaffine_before_build[i] + p.displacement[i]);
    out.omega[i] = arr(p.omega[i]);
    out.force[i] = arr(p.force[i]);
    out.torque[i] = arr(p.torque[i]);
    out.active_direction[i] = (on && p.active[i])
                                  ? arr(act.direction_at(p.id[i], runs, p.tumble[i]))
                                  : Vec3d{0.0, 0.0, 0.0};
    out.radius[i] = p.radius[i];
    out.id[i] = p.id[i];
    out.type[i] = p.type[i];
    out.active[i] = p.active[i];
  }
}

// The pairs in contact (and, with `include_lubrication`, those in lubrication only) in the
// pair list's order, each contact counted in both particles' coordination.
void add_pairs(const engine::Simulation& sim, bool include_lubrication, ParticleFrame& particles,
               ContactFrame& c) {
  const auto& p = sim.particles();
  const auto& pairs = sim.pairs();
  const auto& pf = sim.forces().pair_forces();
  const engine::ContactModel& contact_model = sim.forces().contact_model();
  for (std::size_t k = 0; k < pairs.size() && k < pf.state.size(); ++k) {
    const std::uint8_t state = pf.state[k];
    const bool contact = state & engine::kPairContact;
    if (!contact && !(include_lubrication && (state & engine::kPairLubrication))) continue;
    const auto i = pairs.first()[k], j = pairs.second()[k];
    if (contact) {
      ++particles.coordination[i];
      ++particles.coordination[j];
    }
    const engine::Vec3 r = sim.box().minimum_image(p.position[i], p.position[j]).r;
    c.position_i.push_back(arr(p.position[i]));
    c.position_j.push_back(arr(p.position[j]));
    c.separation.push_back(arr(r));
    // Overlap delta = a_i + a_j - |r| (the negative gap for a lubrication-only pair).
    const double overlap = p.radius[i] + p.radius[j] - engine::norm(r);
    engine::Vec3 force{};
    double fn = 0.0, ft = 0.0;
    if (contact) {
      const engine::ContactForce cf = sim.forces().contact_forces(p, pairs, sim.box(), k);
      force = cf.normal + cf.tangential;
      fn = engine::normal_force_magnitude(contact_model, -overlap);
      ft = engine::norm(cf.tangential);
    }
    c.force.push_back(arr(force));
    c.fn.push_back(fn);
    c.ft.push_back(ft);
    c.overlap.push_back(overlap);
    c.sliding.push_back((state & engine::kPairSliding) ? 1 : 0);
    c.lubrication_only.push_back(contact ? 0 : 1);
    c.i.push_back(p.id[i]);
    c.j.push_back(p.id[j]);
  }
}

}  // namespace

Frame make_frame(const engine::Simulation& sim, bool include_lubrication) {
  Frame f;
  f.time = sim.time();
  f.strain = sim.strain();
  f.box = {sim.box().length(), sim.box().offset()};
  sim.forces().pair_forces().require_detail();
  add_particles(sim, f.particles);
  add_pairs(sim, include_lubrication, f.particles, f.contacts);
  return f;
}

}  // namespace densa::io
