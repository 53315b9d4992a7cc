// Standard error of the mean of a correlated series by Flyvbjerg–Petersen blocking
// (J. Chem. Phys. 91, 461 (1989); docs/model.md "Steady-state statistics"):
//   level 0 holds the n samples; level k+1 replaces neighbouring pairs of level k by their mean
//   (an odd last block is dropped), so a level-k block averages 2^k consecutive samples.
//   At each level with m >= 2 blocks b_i of mean b: err_k = sqrt(sum (b_i - b)^2 / (m (m - 1))),
//   whose own statistical error is err_k / sqrt(2 (m - 1)).
// err_k grows with k while the blocks are correlated and levels off once they are independent.
// The level reported is the first satisfying Wolff's and Lee et al.'s criterion for the optimal
// block length B = 2^k (Comput. Phys. Commun. 156, 143 (2004) Eq. 47; Phys. Rev. E 83, 066706
// (2011) Eq. 14):  B^3 > 2 n (err_k / err_0)^4,  among the levels with at least `min_blocks`
// blocks. When none satisfies it the series is too short for its correlation: the estimate from
// the deepest such level is reported as a lower bound, with plateau = false. A series constant
// but for rounding (err_0 <= 1e-12 |mean|) is settled at level 0.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace densa::engine {

struct BlockingLevel {
  int level = 0;            // blocks of 2^level samples
  std::int64_t blocks = 0;  // m
  double err = 0.0;         // err_k
  double err_of_err = 0.0;  // err_k / sqrt(2 (m - 1))
};

struct BlockingError {
  std::vector<BlockingLevel> levels;  // every level with >= 2 blocks, level 0 first
  std::optional<double> err;          // at `level`; none when no level has min_blocks blocks
  std::optional<double> err_naive;    // err_0 (the samples taken as independent)
  std::optional<int> level;           // the level reported
  bool plateau = false;               // the level satisfies the criterion
  // The level's blocks, the effectively independent ones when plateau is true.
  std::int64_t blocks() const;
};

// `min_blocks` >= 2: the fewest blocks a level may have for its err_k to be used.
BlockingError blocking_error(const std::vector<double>& samples, int min_blocks);

}  // namespace densa::engine
