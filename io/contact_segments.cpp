#include "io/contact_segments.hpp"

#include <cmath>

namespace densa::io {

std::vector<Segment> contact_segments(const ContactFrame& c, bool include_lubrication) {
  std::vector<Segment> out;
  out.reserve(c.size() + c.size() / 4);
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!include_lubrication && c.lubrication_only[k]) continue;
    const Vec3d& pi = c.position_i[k];
    const Vec3d& pj = c.position_j[k];
    const Vec3d& r = c.separation[k];
    double mismatch = 0.0, len2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double d = (pi[a] - pj[a]) - r[a];
      mismatch += d * d;
      len2 += r[a] * r[a];
    }
    if (mismatch <= 1e-18 * (1.0 + len2)) {
      out.push_back({pi, pj, k});
    } else {
      Vec3d mid_i{}, mid_j{};
      for (int a = 0; a < 3; ++a) {
        mid_i[a] = pi[a] - 0.5 * r[a];
        mid_j[a] = pj[a] + 0.5 * r[a];
      }
      out.push_back({pi, mid_i, k});
      out.push_back({pj, mid_j, k});
    }
  }
  return out;
}

}  // namespace densa::io
