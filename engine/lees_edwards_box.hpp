// The sheared periodic box (SPEC §1 "Flow"). The image of the box above (y + L) is displaced by
// +offset in x and moves with +shear_rate*L in x. Every pair computation, the stress and the
// writers take their images from these functions; the neighbour search takes each neighbour
// cell's image from the cell grid and applies it with minimum_image's own subtractions
// (CellList::candidate_runs), so the same separation to the bit.
#pragma once

#include <cmath>

#include "engine/vec3.hpp"

namespace densa::engine {

struct PairImage {
  Vec3 r;           // r_i - r_j(image): minimum-image separation
  int y_image = 0;  // j's image is shifted by y_image*L in y (and y_image*offset in x)
};

class LeesEdwardsBox {
 public:
  LeesEdwardsBox() = default;
  LeesEdwardsBox(double length, double shear_rate)
      : length_(length), inv_length_(1.0 / length), shear_rate_(shear_rate) {}

  double length() const { return length_; }
  double volume() const { return length_ * length_ * length_; }
  double shear_rate() const { return shear_rate_; }
  double offset() const { return offset_; }
  // Set the offset from the accumulated strain: offset = (strain * L) mod L.
  void set_strain(double strain) {
    offset_ = std::fmod(strain * length_, length_);
    if (offset_ < 0) offset_ += length_;
  }

  // Minimum-image separation r_i - r_j across periodic and Lees–Edwards boundaries.
  PairImage minimum_image(const Vec3& ri, const Vec3& rj) const {
    PairImage p;
    Vec3 d = ri - rj;
    const double ny = std::nearbyint(d.y * inv_length_);
    d.y -= ny * length_;
    d.x -= ny * offset_;
    d.x -= std::nearbyint(d.x * inv_length_) * length_;
    d.z -= std::nearbyint(d.z * inv_length_) * length_;
    p.r = d;
    p.y_image = static_cast<int>(ny);
    return p;
  }

  // u_i - u_j(image): the image of j across the y boundary moves with +y_image*rate*L in x.
  Vec3 velocity_difference(const Vec3& ui, const Vec3& uj, int y_image) const {
    Vec3 du = ui - uj;
    du.x -= y_image * shear_rate_ * length_;
    return du;
  }

  // Brings a particle back into [0, L)^3; crossing y shifts x by the offset and u_x by rate*L,
  // so the non-affine velocity u_x - rate*y is unchanged.
  void wrap(Vec3& r, Vec3& u) const {
    if (r.y >= length_ || r.y < 0.0) {
      const double ny = std::floor(r.y / length_);
      r.y -= ny * length_;
      r.x -= ny * offset_;
      u.x -= ny * shear_rate_ * length_;
      if (r.y >= length_) r.y -= length_;  // guard against rounding to exactly L
    }
    if (r.x >= length_ || r.x < 0.0) {
      r.x -= std::floor(r.x / length_) * length_;
      if (r.x >= length_) r.x -= length_;
    }
    if (r.z >= length_ || r.z < 0.0) {
      r.z -= std::floor(r.z / length_) * length_;
      if (r.z >= length_) r.z -= length_;
    }
  }

  // Background flow U(r) = rate * y x, vorticity Omega = -rate/2 z (SPEC §1).
  Vec3 flow_velocity(const Vec3& r) const { return {shear_rate_ * r.y, 0.0, 0.0}; }
  Vec3 flow_vorticity() const { return {0.0, 0.0, -0.5 * shear_rate_}; }

 private:
  double length_ = 1.0;
  double inv_length_ = 1.0;
  double shear_rate_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace densa::engine
