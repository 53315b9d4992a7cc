// Steady-state mean and standard error from block averages (SPEC §2): the samples in the
// window are cut into B consecutive blocks of equal length; err = sd(block means)/sqrt(B).
#pragma once

#include <vector>

namespace densa::engine {

struct BlockEstimate {
  double mean = 0.0;
  double err = 0.0;
  int samples = 0;
  int blocks = 0;
};

BlockEstimate block_average(const std::vector<double>& samples, int blocks);

}  // namespace densa::engine
