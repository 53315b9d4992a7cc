// `densa analyze` reports the non-affine mean-square displacement of a run's particle frames
// (docs/model.md, "Unwrapped positions"): over the window, from the frames' own
// nonaffine_displacement arrays matched by id, and against the lag in nonaffine_msd_frames.csv;
// frames without the array (an older densa's) give "n/a", not a number.
#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/observables/mean_square_displacement.hpp"
#include "io/pvd_collection.hpp"
#include "io/vtu_common.hpp"
#include "io/vtu_reader.hpp"
#include "tests/support/cli_helpers.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using engine::Vec3;

std::map<std::int64_t, Vec3> displacement_by_id(const fs::path& file) {
  auto grid = io::read_vtu(file);
  vtkDataArray* d = grid->GetPointData()->GetArray("nonaffine_displacement");
  vtkDataArray* id = grid->GetPointData()->GetArray("id");
  std::map<std::int64_t, Vec3> out;
  if (!d || !id) return out;
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i) {
    double v[3];
    d->GetTuple(i, v);
    out[static_cast<std::int64_t>(id->GetComponent(i, 0))] = {v[0], v[1], v[2]};
  }
  return out;
}

TEST(AnalyzeMsd, ReportsTheNonAffineMsdOfTheFramesById) {
  testing_support::ScratchDir dir("densa_analyze_msd_");
  std::ofstream(dir.path / "c.toml")
      << "[system]\nn = 200\nphi = 0.5\n[active]\nfraction = 0.5\nforce = 1.0\n"
         "persistence = 0.5\n[shear]\nrate = 0.01\nstrain = 0.02\n[output]\n"
         "thermo_every = 0.005\nvtk_every = 0.005\n";
  const fs::path run = dir.path / "run";
  ASSERT_EQ(
      testing_support::run_densa("run " + (dir.path / "c.toml").string() + " --out " + run.string())
          .code,
      0);
  const auto r = testing_support::run_densa("analyze " + run.string() + " --from 0.005");
  ASSERT_EQ(r.code, 0) << r.output;

  // The frames in [0.005, 0.02]: 000001 to 000004 (the 10 pair displacements between them).
  const auto pvd = io::PvdCollection::load(run / "particles.pvd");
  ASSERT_EQ(pvd.entries().size(), 5u);
  std::vector<std::map<std::int64_t, Vec3>> frames;
  for (std::size_t k = 1; k < 5; ++k)
    frames.push_back(displacement_by_id(run / pvd.entries()[k].file));
  double window = 0.0;
  for (const auto& [id, d] : frames.back()) window += norm2(d - frames.front().at(id));
  window /= static_cast<double>(frames.front().size());
  ASSERT_GT(window, 0.0);
  const std::size_t at = r.output.find("non-affine MSD over the window");
  ASSERT_NE(at, std::string::npos) << r.output;
  const std::size_t colon = r.output.find("): ", at);
  EXPECT_NEAR(std::stod(r.output.substr(colon + 3)), window, 1e-5 * window) << r.output;

  // The CSV: lag 1 averaged over the three origins.
  std::ifstream csv(run / "nonaffine_msd_frames.csv");
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  EXPECT_EQ(header, "lag_strain,lag_time,msd,msd_x,msd_y,msd_z,origins");
  double lag1 = 0.0;
  for (std::size_t k = 0; k + 1 < frames.size(); ++k)
    for (const auto& [id, d] : frames[k + 1]) lag1 += norm2(d - frames[k].at(id));
  lag1 /= 3.0 * static_cast<double>(frames.front().size());
  std::stringstream row(first);
  std::vector<double> v;
  for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
  ASSERT_EQ(v.size(), 7u);
  EXPECT_NEAR(v[0], 0.005, 1e-9);
  EXPECT_NEAR(v[2], lag1, 1e-6 * lag1);
  EXPECT_NEAR(v[3] + v[4] + v[5], v[2], 1e-6 * v[2]);
  EXPECT_EQ(v[6], 3.0);

  // Frames written without the array: no number.
  for (const auto& e : pvd.entries()) {
    auto grid = io::read_vtu(run / e.file);
    grid->GetPointData()->RemoveArray("nonaffine_displacement");
    io::vtu::write_atomically(*grid, run / e.file);
  }
  const auto old = testing_support::run_densa("analyze " + run.string() + " --from 0.005");
  ASSERT_EQ(old.code, 0) << old.output;
  EXPECT_NE(old.output.find("non-affine MSD: n/a"), std::string::npos) << old.output;
}

// The averaging itself: equally spaced samples average every origin, others only the first.
TEST(AnalyzeMsd, AveragesEveryOriginOnlyForEquallySpacedSamples) {
  engine::MeanSquareDisplacement msd;
  for (int s = 0; s < 4; ++s)
    msd.add_sample(0.5 * s, 0.1 * s, {Vec3{static_cast<double>(s * s), 0, 0}, Vec3{0, 1.0 * s, 0}});
  ASSERT_TRUE(msd.equally_spaced());
  const auto lags = msd.lags();
  ASSERT_EQ(lags.size(), 3u);
  // Lag 1: x steps 1, 3, 5 for particle 0 and y steps 1 for particle 1.
  EXPECT_DOUBLE_EQ(lags[0].msd, (1.0 + 9.0 + 25.0 + 3.0) / 6.0);
  EXPECT_EQ(lags[0].origins, 3u);
  EXPECT_DOUBLE_EQ(lags[0].time, 0.5);
  EXPECT_DOUBLE_EQ(lags[2].msd, (81.0 + 9.0) / 2.0);
  EXPECT_DOUBLE_EQ(msd.whole_window().msd, lags[2].msd);
  engine::MeanSquareDisplacement uneven;
  for (double t : {0.0, 1.0, 3.0}) uneven.add_sample(t, t, {Vec3{t, 0, 0}});
  EXPECT_FALSE(uneven.equally_spaced());
  EXPECT_EQ(uneven.lags()[0].origins, 1u);
  EXPECT_DOUBLE_EQ(uneven.lags()[0].msd, 1.0);
  EXPECT_THROW(uneven.add_sample(4.0, 4.0, {Vec3{}, Vec3{}}), InputError);
}

}  // namespace
}  // namespace densa
