// The sheared periodic box (docs/model.md, "Particles and flow"). The image of the box above
// (y + L) is displaced by +offset in x and moves with +shear_rate*L in x. Every pair computation,
// the stress and the writers take their images from these functions; the neighbour search takes
// each neighbour cell's image from the cell grid and applies it with minimum_image's own
// subtractions (CellList::candidate_runs), so the same separation to the bit.
#pragma once

#include <cmath>

#include "engine/vec3.hpp"

namespace densa::engine {

// How many box lengths a particle's wrapping has moved it by, per axis, since its unwrapped
// position was its position: LeesEdwardsBox::wrap() counts, LeesEdwardsBox::unwrap() adds back.
// Whole numbers, held as doubles (exact below 2^53; no count, however absurd the motion that
// made it, overflows).
struct PeriodicImage {
  double x = 0.0, y = 0.0, z = 0.0;
};

struct PairImage {
  Vec3 r;           // r_i - r_j(image): minimum-image separation
  int y_image = 0;  // j's image is shifted by y_image*L in y (and y_image*offset in x)
};

// The non-affine velocity u - rate y x: a particle's velocity less the background flow at its
// position (docs/model.md, "Stress and observables"). Unchanged by a wrap across y (wrap()).
inline Vec3 nonaffine_velocity(const Vec3& u, const Vec3& r, double rate) {
  Vec3 na = u;
  na.x -= rate * r.y;
  return na;
}

class LeesEdwardsBox {
 public:
  LeesEdwardsBox() = default;
  LeesEdwardsBox(double length, double shear_rate)
      : length_(length), inv_length_(1.0 / length), shear_rate_(shear_rate) {}

  double length() const { return length_; }
  double volume() const { return length_ * length_ * length_; }
  double shear_rate() const { return shear_rate_; }
  void set_shear_rate(double rate) { shear_rate_ = rate; }
  double offset() const { return offset_; }
  // Set the offset from the accumulated strain: offset = (strain * L) mod L, and the whole
  // turns (strain * L - offset) / L it has made.
  void set_strain(double strain) {
    const double shift = strain * length_;
    offset_ = std::fmod(shift, length_);
    if (offset_ < 0) offset_ += length_;
    offset_turns_ = std::nearbyint((shift - offset_) * inv_length_);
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
    PeriodicImage ignored;
    wrap(r, u, ignored);
  }
  // The same, and `image` counts the lengths it moved r by (see unwrap()).
  void wrap(Vec3& r, Vec3& u, PeriodicImage& image) const {
    if (r.y >= length_ || r.y < 0.0) {
      const double ny = into_box(r.y);
      r.x -= ny * offset_;
      u.x -= ny * shear_rate_ * length_;
      image.y += ny;
      // The x shift of the image above is offset = strain L - turns L: its turns are x images.
      image.x -= ny * offset_turns_;
    }
    if (r.x >= length_ || r.x < 0.0) image.x += into_box(r.x);
    if (r.z >= length_ || r.z < 0.0) image.z += into_box(r.z);
  }

  // The unwrapped position of a particle at r whose wrapping counted `image`: where it is in
  // the unbounded sheared space, whose copy k_y boxes up is displaced by k_y strain L in x
  // (docs/model.md, "Unwrapped positions"). Continuous in time, moving with the particle's
  // own velocity u + k_y rate L x (the velocity u stored is its image's in [0, L)^3).
  Vec3 unwrap(const Vec3& r, const PeriodicImage& image) const {
    const double x_images = image.x + image.y * offset_turns_;  // whole: exact
    return {r.x + x_images * length_ + image.y * offset_, r.y + image.y * length_,
            r.z + image.z * length_};
  }

  // Background flow U(r) = rate * y x, vorticity Omega = -rate/2 z (docs/model.md).
  Vec3 flow_velocity(const Vec3& r) const { return {shear_rate_ * r.y, 0.0, 0.0}; }
  Vec3 flow_vorticity() const { return {0.0, 0.0, -0.5 * shear_rate_}; }

 private:
  double length_ = 1.0;
  double inv_length_ = 1.0;
  double shear_rate_ = 0.0;
  double offset_ = 0.0;
  double offset_turns_ = 0.0;  // a whole number

  // Moves c into [0, L) by a whole number n of lengths, c -= n L, and returns n. A c a rounding
  // error below a multiple of L (c - n L rounds to L) or above one (rounds below 0) ends on
  // that multiple's face, with n counted to match.
  double into_box(double& c) const {
    double n = std::floor(c / length_);
    double moved = c - n * length_;
    if (moved >= length_) {
      n += 1.0;
      moved = c - n * length_;
    }
    c = moved < 0.0 ? 0.0 : moved;
    return n;
  }
};

}  // namespace densa::engine
