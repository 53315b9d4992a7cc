#include "io/config_key_table.hpp"

namespace densa::io::config_table {

using engine::Parameters;

const std::vector<Key>& keys() {
  static const std::vector<Key> k = {
      {"system", "n", Kind::integer, [](Parameters& p) -> void* { return &p.system.n; }},
      {"system", "phi", Kind::real, [](Parameters& p) -> void* { return &p.system.phi; }},
      {"system", "radii", Kind::pair,
       [](Parameters& p) -> void* {
         static thread_local PairRef r;
         r = {&p.system.radius_small, &p.system.radius_large};
         return &r;
       }},
      {"system", "fractions", Kind::pair,
       [](Parameters& p) -> void* {
         static thread_local double f[2];
         static thread_local PairRef r;
         f[0] = p.system.fraction_small;
         f[1] = 1.0 - p.system.fraction_small;
         r = {&f[0], &f[1]};
         return &r;
       }},
      {"system", "seed", Kind::integer, [](Parameters& p) -> void* { return &p.system.seed; }},
      {"system", "density", Kind::real, [](Parameters& p) -> void* { return &p.system.density; }},
      {"fluid", "viscosity", Kind::real, [](Parameters& p) -> void* { return &p.fluid.viscosity; }},
      {"contact", "kn", Kind::real, [](Parameters& p) -> void* { return &p.contact.kn; }},
      {"contact", "kt", Kind::real, [](Parameters& p) -> void* { return &p.contact.kt; }},
      {"contact", "friction", Kind::real,
       [](Parameters& p) -> void* { return &p.contact.friction; }},
      {"contact", "friction_model", Kind::string,
       [](Parameters& p) -> void* { return &p.contact.friction_model; }},
      {"contact", "critical_load", Kind::real,
       [](Parameters& p) -> void* { return &p.contact.critical_load; }},
      {"lubrication", "enabled", Kind::boolean,
       [](Parameters& p) -> void* { return &p.lubrication.enabled; }},
      {"lubrication", "h_cut", Kind::real,
       [](Parameters& p) -> void* { return &p.lubrication.h_cut; }},
      {"lubrication", "h_min", Kind::real,
       [](Parameters& p) -> void* { return &p.lubrication.h_min; }},
      {"repulsion", "force", Kind::real, [](Parameters& p) -> void* { return &p.repulsion.force; }},
      {"repulsion", "length", Kind::real,
       [](Parameters& p) -> void* { return &p.repulsion.length; }},
      {"repulsion", "cutoff", Kind::real,
       [](Parameters& p) -> void* { return &p.repulsion.cutoff; }},
      {"shear", "rate", Kind::real, [](Parameters& p) -> void* { return &p.shear.rate; }},
      {"shear", "strain", Kind::real, [](Parameters& p) -> void* { return &p.shear.strain; }},
      {"active", "fraction", Kind::real, [](Parameters& p) -> void* { return &p.active.fraction; }},
      {"active", "force", Kind::real, [](Parameters& p) -> void* { return &p.active.force; }},
      {"active", "persistence", Kind::real,
       [](Parameters& p) -> void* { return &p.active.persistence; }},
      {"active", "start_strain", Kind::real,
       [](Parameters& p) -> void* { return &p.active.start_strain; }},
      {"active", "phase", Kind::string, [](Parameters& p) -> void* { return &p.active.phase; }},
      {"active", "clock", Kind::string, [](Parameters& p) -> void* { return &p.active.clock; }},
      {"active", "zero_net_force", Kind::boolean,
       [](Parameters& p) -> void* { return &p.active.zero_net_force; }},
      {"run", "dt", Kind::real, [](Parameters& p) -> void* { return &p.run.dt; }},
      {"run", "threads", Kind::integer, [](Parameters& p) -> void* { return &p.run.threads; }},
      {"run", "skin", Kind::real, [](Parameters& p) -> void* { return &p.run.skin; }},
      {"run", "max_overlap", Kind::real, [](Parameters& p) -> void* { return &p.run.max_overlap; }},
      {"run", "force", Kind::boolean, [](Parameters& p) -> void* { return &p.run.force; }},
      {"run", "prefetch", Kind::string, [](Parameters& p) -> void* { return &p.run.prefetch; }},
      {"run", "sort_every", Kind::integer,
       [](Parameters& p) -> void* { return &p.run.sort_every; }},
      {"output", "dir", Kind::string, [](Parameters& p) -> void* { return &p.output.dir; }},
      {"output", "thermo_every", Kind::real,
       [](Parameters& p) -> void* { return &p.output.thermo_every; }},
      {"output", "vtk_every", Kind::real,
       [](Parameters& p) -> void* { return &p.output.vtk_every; }},
      {"output", "render_every", Kind::real,
       [](Parameters& p) -> void* { return &p.output.render_every; }},
      {"output", "checkpoint_every", Kind::real,
       [](Parameters& p) -> void* { return &p.output.checkpoint_every; }},
      {"output", "checkpoint_minutes", Kind::real,
       [](Parameters& p) -> void* { return &p.output.checkpoint_minutes; }},
      {"output", "progress_seconds", Kind::real,
       [](Parameters& p) -> void* { return &p.output.progress_seconds; }},
      {"output", "vtk_lubrication_pairs", Kind::boolean,
       [](Parameters& p) -> void* { return &p.output.vtk_lubrication_pairs; }},
      {"analysis", "steady_start", Kind::real,
       [](Parameters& p) -> void* { return &p.analysis.steady_start; }},
      {"analysis", "blocks", Kind::integer,
       [](Parameters& p) -> void* { return &p.analysis.blocks; }},
      {"analysis", "theta_blocks", Kind::integer,
       [](Parameters& p) -> void* { return &p.analysis.theta_blocks; }},
      {"analysis", "correlation_every", Kind::real,
       [](Parameters& p) -> void* { return &p.analysis.correlation_every; }},
      {"analysis", "correlation_bins", Kind::integer,
       [](Parameters& p) -> void* { return &p.analysis.correlation_bins; }},
  };
  return k;
}

const Key* find_key(const std::string& section, const std::string& name) {
  for (const auto& k : keys())
    if (section == k.section && name == k.name) return &k;
  return nullptr;
}

const char* kind_name(Kind k) {
  switch (k) {
    case Kind::integer:
      return "an integer";
    case Kind::real:
      return "a number";
    case Kind::boolean:
      return "true or false";
    case Kind::string:
      return "a string";
    case Kind::pair:
      return "an array of two numbers";
  }
  return "?";
}

}  // namespace densa::io::config_table
