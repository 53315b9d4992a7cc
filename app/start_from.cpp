#include "app/start_from.hpp"

#include <fmt/format.h>

#include <cmath>

#include "engine/errors.hpp"
#include "engine/physics/activity.hpp"
#include "io/checkpoint.hpp"

namespace densa::app {

namespace fs = std::filesystem;
using engine::Parameters;

fs::path checkpoint_of(const fs::path& from) {
  return fs::is_directory(from) ? from / "checkpoint.bin" : from;
}

namespace {

// The saved strain (time when shear.rate = 0).
double saved_clock(const engine::Simulation& sim) {
  return sim.params().shear.rate > 0.0 ? sim.strain() : sim.time();
}

void check_same_system(const Parameters& saved, const Parameters& p, const fs::path& file) {
  auto refuse = [&](const char* key, const std::string& there, const std::string& here) {
    throw InputError(fmt::format(
        "--from {}: {} is {} there and {} here; a run from a saved state keeps its system "
        "(system.n, system.radii, system.fractions, system.phi)",
        file.string(), key, there, here));
  };
  if (saved.system.n != p.system.n)
    refuse("system.n", std::to_string(saved.system.n), std::to_string(p.system.n));
  if (saved.system.radius_small != p.system.radius_small ||
      saved.system.radius_large != p.system.radius_large)
    refuse("system.radii",
           fmt::format("[{}, {}]", saved.system.radius_small, saved.system.radius_large),
           fmt::format("[{}, {}]", p.system.radius_small, p.system.radius_large));
  if (saved.system.fraction_small != p.system.fraction_small)
    refuse("system.fractions", fmt::format("{}", saved.system.fraction_small),
           fmt::format("{}", p.system.fraction_small));
  if (saved.system.phi != p.system.phi)
    refuse("system.phi", fmt::format("{}", saved.system.phi), fmt::format("{}", p.system.phi));
}

void check_clock(double clock, const Parameters& p, const fs::path& file) {
  if (!(p.shear.strain > clock))
    throw InputError(fmt::format(
        "--from {}: shear.strain = {} must exceed the saved state's strain {:.6g} (the run goes "
        "on from it to shear.strain)",
        file.string(), p.shear.strain, clock));
}

}  // namespace

void check_start_from(const Parameters& p, const fs::path& from) {
  const fs::path file = checkpoint_of(from);
  const io::LoadedCheckpoint ck = io::read_checkpoint(file);
  check_same_system(ck.params, p, file);
  check_clock(saved_clock(*ck.sim), p, file);
}

std::unique_ptr<engine::Simulation> simulation_from(const Parameters& p_in, const fs::path& from,
                                                    const fs::path& out) {
  const fs::path file = checkpoint_of(from);
  std::error_code ec;
  if (fs::exists(out) && fs::equivalent(fs::absolute(file).parent_path(), out, ec))
    throw InputError(fmt::format(
        "--from {}: the new run would overwrite the state it starts from; give it another --out",
        file.string()));
  io::LoadedCheckpoint ck = io::read_checkpoint(file);
  check_same_system(ck.params, p_in, file);
  const double clock = saved_clock(*ck.sim);
  check_clock(clock, p_in, file);

  Parameters p = p_in;
  if (p.analysis.steady_start < 0.0) p.analysis.steady_start = 0.5 * (clock + p.shear.strain);
  engine::ParticleStore particles = ck.sim->particles();
  // The new config's active set, masses and moments of inertia (m = 4/3 pi rho a^3, I = 2/5 m a^2).
  const engine::Activity activity(p.active, static_cast<std::uint64_t>(p.system.seed),
                                  p.shear.rate);
  const auto active = activity.choose_active(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i) {
    particles.active[i] = active[static_cast<std::size_t>(particles.id[i])];
    particles.mass[i] = engine::sphere_mass(p.system.density, particles.radius[i]);
    particles.inertia[i] = engine::sphere_inertia(particles.mass[i], particles.radius[i]);
  }
  const double length = ck.sim->box().length();
  auto sim = std::make_unique<engine::Simulation>(p, std::move(particles), length);
  const engine::PairList& saved = ck.sim->pairs();
  sim->pairs().assign(saved.first(), saved.second(), saved.history(), sim->particles().size(),
                      saved.builds());
  // The clock goes on from the saved strain, in whole steps of the new time step.
  const double per_step = p.shear.rate > 0.0 ? p.shear.rate * sim->dt() : sim->dt();
  const auto step = static_cast<std::int64_t>(std::llround(clock / per_step));
  sim->set_clock(static_cast<double>(step) * sim->dt(), step);
  sim->set_build_time(sim->time());
  sim->refresh();  // the neighbour list for the new cutoffs (springs carried over), forces
  return sim;
}

}  // namespace densa::app
