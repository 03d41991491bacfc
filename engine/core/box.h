// The sheared periodic box with its Lees-Edwards offset (docs/physics.md §4.8; LF_DEM System.cpp periodize,
// periodizeDiff). Flow x, gradient z, vorticity y; ly = 0 marks a monolayer in the x-z plane.
#pragma once
#include <cmath>

#include "kernels/vec.h"

namespace thicket {

struct Box {
  double lx = 0, ly = 0, lz = 0;
  double offset = 0;  // Lees-Edwards offset D of the top image, kept in [0, lx)

  bool monolayer() const { return ly == 0.0; }
  // 3D: lx ly lz; monolayer: lx lz (the layer is given a thickness of one a, docs/physics.md §5.1).
  double volume() const { return monolayer() ? lx * lz : lx * ly * lz; }

  // Minimum image of x_j - x_i. zOffset is -1, 0 or +1: the image of j used lies zOffset boxes up, and its
  // velocity is U_j + zOffset * shearRate * lz x.
  Vec3 separation(const Vec3& xi, const Vec3& xj, int& zOffset) const {
    Vec3 d = xj - xi;
    zOffset = 0;
    if (d.z() > 0.5 * lz) {
      d.z() -= lz;
      d.x() -= offset;
      zOffset = -1;
    } else if (d.z() < -0.5 * lz) {
      d.z() += lz;
      d.x() += offset;
      zOffset = 1;
    }
    d.x() -= lx * std::round(d.x() / lx);
    if (!monolayer()) d.y() -= ly * std::round(d.y() / ly);
    return d;
  }

  // Wraps a position into [0,lx) x [0,ly) x [0,lz), shifting x by the offset when z crosses. Returns +1 if
  // it crossed the top (its image one box up is the unwrapped particle), -1 the bottom, 0 otherwise.
  int wrap(Vec3& x) const {
    int crossed = 0;
    if (x.z() >= lz) {
      x.z() -= lz;
      x.x() -= offset;
      crossed = 1;
    } else if (x.z() < 0) {
      x.z() += lz;
      x.x() += offset;
      crossed = -1;
    }
    x.x() -= lx * std::floor(x.x() / lx);
    if (!monolayer()) x.y() -= ly * std::floor(x.y() / ly);
    if (x.x() >= lx) x.x() = 0.0;  // rounding at the upper edge
    if (!monolayer() && x.y() >= ly) x.y() = 0.0;
    return crossed;
  }

  // Advances the offset by a strain increment, dD = d(strain) * lz, kept in [0, lx).
  void shear(double strainIncrement) {
    offset += strainIncrement * lz;
    offset -= lx * std::floor(offset / lx);
    if (offset >= lx) offset = 0.0;
  }
};

}  // namespace thicket
