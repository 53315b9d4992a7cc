// The force colour scale: a sequential, perceptually uniform map (matplotlib's "inferno",
// reversed, its palest end trimmed) from pale yellow (|F_c| = 0) to near-black (|F_c| >= cap),
// readable on the white background. 256 entries, clamped: forces above the cap get the last.
#pragma once

#include <array>
#include <cstdint>

namespace densa::render {

using Rgb8 = std::array<std::uint8_t, 3>;

inline constexpr int colormap_size = 256;

// Entry k of the table, k in [0, colormap_size); k is clamped.
Rgb8 colormap_entry(int k);

// The table index vtkLookupTable uses for `force` on the range [0, cap]:
// min(floor(force / cap * colormap_size), colormap_size - 1), 0 below 0.
int colormap_index(double force, double cap);

// The colour of a contact carrying |F_c| = force on the scale [0, cap].
Rgb8 force_colour(double force, double cap);

}  // namespace densa::render
