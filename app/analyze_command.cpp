#include "app/analyze_command.hpp"

#include <fmt/format.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include "engine/errors.hpp"
#include "engine/observables/mean_square_displacement.hpp"
#include "engine/observables/velocity_correlation.hpp"
#include "io/pvd_collection.hpp"
#include "io/summary.hpp"
#include "io/vtu_reader.hpp"

namespace densa::app {

namespace {

namespace fs = std::filesystem;

struct AnalyzeArgs {
  std::string dir;
  double from = -1.0;  // < 0: half of the last frame's strain
  double to = std::numeric_limits<double>::infinity();
  int bins = 40;
  double r_min = 2.0;
  std::string out;
  std::string msd_out;
};

// Particle k's non-affine displacement by id from a frame, or nothing if the frame has no
// nonaffine_displacement (written by densa before it had one) or no ids 0..N-1.
std::optional<std::vector<engine::Vec3>> nonaffine_by_id(vtkUnstructuredGrid& grid) {
  vtkDataArray* d = grid.GetPointData()->GetArray("nonaffine_displacement");
  vtkDataArray* id = grid.GetPointData()->GetArray("id");
  const vtkIdType n = grid.GetNumberOfPoints();
  if (!d || !id || d->GetNumberOfComponents() != 3 || id->GetNumberOfComponents() != 1 ||
      d->GetNumberOfTuples() != n || id->GetNumberOfTuples() != n)
    return std::nullopt;
  std::vector<engine::Vec3> out(static_cast<std::size_t>(n));
  std::vector<bool> seen(static_cast<std::size_t>(n), false);
  for (vtkIdType i = 0; i < n; ++i) {
    const double k = id->GetComponent(i, 0);
    if (!(k >= 0.0 && k < static_cast<double>(n))) return std::nullopt;
    const auto slot = static_cast<std::size_t>(k);
    if (seen[slot]) return std::nullopt;
    seen[slot] = true;
    double v[3];
    d->GetTuple(i, v);
    out[slot] = {v[0], v[1], v[2]};
  }
  return out;
}

void write_msd(const fs::path& file, const engine::MeanSquareDisplacement& msd) {
  std::string s = "lag_strain,lag_time,msd,msd_x,msd_y,msd_z,origins\n";
  for (const auto& l : msd.lags())
    s += fmt::format("{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{}\n", l.strain, l.time, l.msd,
                     l.components.x, l.components.y, l.components.z, l.origins);
  io::write_text_file(file, s);
}

int run_analyze(const AnalyzeArgs& a) {
  const fs::path dir = a.dir;
  const auto pvd = io::PvdCollection::load(dir / "particles.pvd");
  if (pvd.entries().empty())
    throw InputError(fmt::format("no particle frames in '{}'", (dir / "particles.pvd").string()));
  const double last = pvd.entries().back().timestep;
  const double from = a.from >= 0.0 ? a.from : 0.5 * last;
  engine::VelocityCorrelation corr;
  engine::MeanSquareDisplacement msd;
  bool have_displacements = true;
  int frames = 0;
  for (const auto& e : pvd.entries()) {
    if (e.timestep < from - 1e-12 || e.timestep > a.to + 1e-12) continue;
    const fs::path file = dir / e.file;
    auto grid = io::read_vtu(file);
    const double L = io::field_value(*grid, "BoxLength").value_or(0.0);
    vtkDataArray* v = grid->GetPointData()->GetArray("nonaffine_velocity");
    if (!(L > 0.0) || !v || v->GetNumberOfComponents() != 3 || !grid->GetPoints() ||
        v->GetNumberOfTuples() != grid->GetNumberOfPoints())
      throw InputError(
          fmt::format("'{}' lacks BoxLength or a nonaffine_velocity per point", file.string()));
    engine::LeesEdwardsBox box(L, 0.0);
    box.set_strain(io::field_value(*grid, "Strain").value_or(e.timestep));
    const auto n = static_cast<std::size_t>(grid->GetNumberOfPoints());
    std::vector<engine::Vec3> pos(n), vel(n);
    for (std::size_t i = 0; i < n; ++i) {
      double x[3], u[3];
      grid->GetPoints()->GetPoint(static_cast<vtkIdType>(i), x);
      v->GetTuple(static_cast<vtkIdType>(i), u);
      pos[i] = {x[0], x[1], x[2]};
      vel[i] = {u[0], u[1], u[2]};
    }
    if (frames == 0) corr = engine::VelocityCorrelation(0.5 * L, a.bins);
    corr.add_sample(pos, vel, box);
    auto d = have_displacements ? nonaffine_by_id(*grid) : std::nullopt;
    if (d && (msd.samples() == 0 || d->size() == n)) {
      const double strain = io::field_value(*grid, "Strain").value_or(e.timestep);
      msd.add_sample(io::field_value(*grid, "Time").value_or(strain), strain, std::move(*d));
    } else {
      have_displacements = false;
    }
    ++frames;
  }
  if (frames == 0)
    throw InputError(fmt::format("no particle frame in the strain window [{}, {}]", from, a.to));
  if (!(corr.pairs_from(a.r_min) > 0.0))
    throw InputError(fmt::format(
        "--rmin {}: c(r) has no pair at r >= {} to fit xi (its bins reach r = L/2 = {:.4g})",
        a.r_min, a.r_min, corr.r_max()));
  const fs::path out = a.out.empty() ? dir / "velocity_correlation_frames.csv" : fs::path(a.out);
  io::write_velocity_correlation(out, corr);
  const auto xi = corr.fit_length(a.r_min);
  std::cout << fmt::format("{} frames in strain [{:.4g}, {:.4g}]: xi = {} (fit from r = {})\n",
                           frames, from, std::min(a.to, last),
                           xi ? fmt::format("{:.4g}", *xi) : std::string("n/a"), a.r_min);
  if (!xi)
    std::cout << "warning: no exponential fit: fewer than 3 bins from --rmin stay above 5 % of "
                 "the first, or c(r) does not decay\n";
  std::cout << fmt::format("c(r) written to {}\n", out.string());
  // The non-affine mean-square displacement (docs/model.md, "Unwrapped positions").
  if (!have_displacements) {
    std::cout << "non-affine MSD: n/a (the frames have no nonaffine_displacement)\n";
  } else if (msd.samples() < 2) {
    std::cout << "non-affine MSD: n/a (one frame in the window)\n";
  } else {
    const fs::path msd_file =
        a.msd_out.empty() ? dir / "nonaffine_msd_frames.csv" : fs::path(a.msd_out);
    write_msd(msd_file, msd);
    const auto w = msd.whole_window();
    std::cout << fmt::format(
        "non-affine MSD over the window (strain {:.4g}, time {:.4g}): {:.6g} "
        "(x {:.6g}, y {:.6g}, z {:.6g})\n",
        w.strain, w.time, w.msd, w.components.x, w.components.y, w.components.z);
    std::cout << fmt::format("MSD against lag ({}) written to {}\n",
                             msd.equally_spaced() ? "every origin frame" : "from the first frame",
                             msd_file.string());
  }
  return 0;
}

}  // namespace

void register_analyze_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<AnalyzeArgs>();
  auto* cmd = app.add_subcommand(
      "analyze", "recompute c(r) and xi, and the non-affine MSD, from a run's particle frames");
  cmd->add_option("dir", args->dir, "run directory (with particles.pvd)")->required();
  cmd->add_option("--from", args->from, "first strain (default: half of the last frame's)");
  cmd->add_option("--to", args->to, "last strain");
  cmd->add_option("--bins", args->bins, "bins of c(r) up to L/2")->check(CLI::Range(1, 100000));
  cmd->add_option("--rmin", args->r_min, "start of the exponential fit (default 2 = 2 a_s)");
  cmd->add_option("--out", args->out, "CSV file (default DIR/velocity_correlation_frames.csv)");
  cmd->add_option("--msd-out", args->msd_out,
                  "non-affine MSD CSV file (default DIR/nonaffine_msd_frames.csv)");
  cmd->callback([args, &exit_code]() { exit_code = run_analyze(*args); });
}

}  // namespace densa::app
