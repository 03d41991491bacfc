// The electrostatic double-layer repulsion of the repulsive-force model (docs/physics.md §3.7; Mari, Seto,
// Morris and Denn, J. Rheol. 2014; LF_DEM RepulsiveForce.cpp): a normal force between every pair in range,
//   F_R = F_R0 a_i a_j/(a_i + a_j) exp(-h/lambda)  for a surface gap h > 0,
//   F_R = F_R0 a_i a_j/(a_i + a_j)                  in contact (h <= 0),
// with h = r - a_i - a_j = xi abar. Pure functions.
#pragma once
#include <cmath>

namespace thicket::repulsion {

struct Parameters {
  double force = 0.0;    // F_R0 in units of the force unit F0 (0: off)
  double length = 0.05;  // the screening (Debye) length lambda, units of the small radius
  bool on() const { return force > 0.0; }
};

// The magnitude of the repulsion (> 0 pushes the pair apart) at reduced gap xi.
inline double repulsiveForce(const Parameters& p, double ai, double aj, double xi) {
  const double geometric = ai * aj / (ai + aj);
  const double h = xi * 0.5 * (ai + aj);
  return p.force * geometric * (h > 0.0 ? std::exp(-h / p.length) : 1.0);
}

}  // namespace thicket::repulsion
