// The mean-square displacement of a series of samples of every particle's displacement (by id;
// `densa analyze` gives it the non-affine displacements of a run's particle frames):
//   MSD(l) = < |d_i(s + l) - d_i(s)|^2 >_{i, s},
// averaged over the particles and over every origin sample s when the samples are equally
// spaced in time (to 1e-6 of their spacing), else from the first sample only.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/vec3.hpp"

namespace densa::engine {

class MeanSquareDisplacement {
 public:
  struct Lag {
    double time = 0.0, strain = 0.0;  // the mean lag between the samples averaged
    double msd = 0.0;
    Vec3 components{};  // <dx^2>, <dy^2>, <dz^2>
    std::size_t origins = 0;
  };

  // One sample: its time, strain and the displacement of particle id k in d[k]. Every sample
  // has the same particles (InputError otherwise).
  void add_sample(double time, double strain, std::vector<Vec3> d);
  std::size_t samples() const { return time_.size(); }
  bool equally_spaced() const;
  // Lags 1 .. samples() - 1 (empty with fewer than two samples).
  std::vector<Lag> lags() const;
  // From the first sample to the last.
  Lag whole_window() const;

 private:
  std::vector<double> time_, strain_;
  std::vector<std::vector<Vec3>> d_;
  Lag between(std::size_t from, std::size_t to, std::size_t step) const;
};

}  // namespace densa::engine
