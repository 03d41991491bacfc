// Small fixed-size linear-algebra types shared by the kernels (Eigen only).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace thicket {
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// N_ab = eps_abc n_c, so that N v = v x n (docs/physics.md §0).
inline Mat3 crossMatrix(const Vec3& n) {
  Mat3 N;
  N << 0.0, n.z(), -n.y(),
       -n.z(), 0.0, n.x(),
       n.y(), -n.x(), 0.0;
  return N;
}

// sym(a (x) b) = (a b^T + b a^T)/2
inline Mat3 symOuter(const Vec3& a, const Vec3& b) {
  Mat3 m = a * b.transpose();
  return 0.5 * (m + m.transpose());
}

// The unit-rate simple-shear strain tensor: only E_xz = E_zx = 1/2 (flow x, gradient z).
inline Mat3 unitShearStrain() {
  Mat3 e = Mat3::Zero();
  e(0, 2) = e(2, 0) = 0.5;
  return e;
}
// The unit-rate vorticity of simple shear, omega = (0, 1/2, 0).
inline Vec3 unitShearVorticity() { return Vec3(0.0, 0.5, 0.0); }
}  // namespace thicket
