// Unknowns per particle: 6 in 3D (U, Omega), 3 for a monolayer (u_x, u_z, omega_y; docs/physics.md §2.8).
// The only place that maps 3-vectors to the solver's unknowns; everything above it is D-generic.
#pragma once
#include "kernels/vec.h"

namespace thicket {

template <int D>
struct Dofs;

template <>
struct Dofs<6> {
  static void put(double* v, const Vec3& f, const Vec3& t) {
    v[0] = f.x(); v[1] = f.y(); v[2] = f.z();
    v[3] = t.x(); v[4] = t.y(); v[5] = t.z();
  }
  static void get(const double* v, Vec3& u, Vec3& w) {
    u = Vec3(v[0], v[1], v[2]);
    w = Vec3(v[3], v[4], v[5]);
  }
  // one-body drag diagonal (docs/physics.md §2.5)
  static double drag(int k, double a) { return k < 3 ? a : (4.0 / 3.0) * a * a * a; }
};

template <>
struct Dofs<3> {
  static void put(double* v, const Vec3& f, const Vec3& t) {
    v[0] = f.x(); v[1] = f.z(); v[2] = t.y();
  }
  static void get(const double* v, Vec3& u, Vec3& w) {
    u = Vec3(v[0], 0.0, v[1]);
    w = Vec3(0.0, v[2], 0.0);
  }
  static double drag(int k, double a) { return k < 2 ? a : (4.0 / 3.0) * a * a * a; }
};

}  // namespace thicket
