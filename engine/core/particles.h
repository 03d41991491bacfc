// Particle arrays, one per field. Positions stay 3-vectors in 2D (y = 0, a monolayer of spheres).
#pragma once
#include <cmath>
#include <vector>

#include "engine/core/box.h"

namespace thicket {

struct Packing {
  int dimension = 2;
  Box box;
  std::vector<Vec3> position;
  std::vector<double> radius;
  double strain = 0;  // accumulated strain (the project's own format keeps it; LF_DEM's does not)
  std::vector<int> label;  // label[k]: particle k's index in the input (engine/packing/spatial_order.h); empty: the same

  int size() const { return static_cast<int>(radius.size()); }
  // area fraction (2D: pi a^2 / (lx lz)) or volume fraction (3D), docs/physics.md §5.1
  double fraction() const {
    double s = 0;
    for (double a : radius) s += dimension == 2 ? M_PI * a * a : (4.0 / 3.0) * M_PI * a * a * a;
    return s / box.volume();
  }
};

}  // namespace thicket
