// Near-field lubrication resistance of a sphere pair: Jeffrey & Onishi (1984) / Jeffrey (1992) leading
// terms, as in docs/physics.md §2.2-§2.8 (LF_DEM LubricationFunctions.h, Lubrication.cpp). Pure functions.
// Internal units: lengths in a, resistances divided by 6 pi eta0 a.
#pragma once
#include <cmath>

#include "kernels/vec.h"

namespace thicket::lub {

// Pair-scalar index: 0 = "11" (i,i), 1 = "12" (i,j), 2 = "21" (j,i), 3 = "22" (j,j).
constexpr int index(int alpha, int beta) { return 2 * alpha + beta; }

// lambda-functions of docs/physics.md §2.3 (p = 1 + lambda)
inline double gXA(double l) { double p = 1 + l; return 2 * l * l / (p * p * p); }
inline double gYA(double l) { double p = 1 + l; return (4.0 / 15) * l * (2 + l + 2 * l * l) / (p * p * p); }
inline double gYB(double l) { double p = 1 + l; return -(1.0 / 5) * l * (4 + l) / (p * p); }
inline double gYC(double l) { return (2.0 / 5) * l / (1 + l); }
inline double hYC(double l) { double p = 1 + l; return (4.0 / 5) * l * l / (p * p * p * p); }
inline double gXG(double l) { double p = 1 + l; return 3 * l * l / (p * p * p); }
inline double gYG(double l) { double p = 1 + l; return (1.0 / 10) * l * (4 - l + 7 * l * l) / (p * p * p); }
inline double gYH(double l) { double p = 1 + l; return (1.0 / 10) * l * (2 - l) / (p * p); }
inline double hYH(double l) { double p = 1 + l; return (1.0 / 20) * l * l * (1 + 7 * l) / (p * p); }
inline double gXM(double l) { double p = 1 + l; return (6.0 / 5) * l * l / (p * p * p); }
inline double hXM(double l) { double p = 1 + l; return (6.0 / 5) * l * l * l / (p * p * p); }
inline double gYM(double l) { double p = 1 + l; return (6.0 / 25) * l * (1 - l + 4 * l * l) / (p * p * p); }
inline double hYM(double l) { double p = 1 + l; return (3.0 / 50) * l * l * (7 - 10 * l + 7 * l * l) / (p * p * p); }

// Geometric pair coefficients (the factor of f_X or f_Y), docs/physics.md §2.3 table.
struct PairScalars {
  double XA[4], YA[4], YB[4], YC[4], XG[4], YG[4], YH[4], XM[4], YM[4];
};

inline PairScalars geometricScalars(double ai, double aj) {
  const double l = aj / ai, il = 1 / l, p = 1 + l, ab = 0.5 * (ai + aj);
  const double ab2 = (2.0 / 3) * ab * ab, ab3 = (4.0 / 3) * ab * ab * ab, ab3m = (10.0 / 9) * ab * ab * ab;
  PairScalars s{};
  s.XA[0] = ai * gXA(l); s.XA[1] = s.XA[2] = -ab * (2 / p) * gXA(l); s.XA[3] = aj * gXA(il);
  s.YA[0] = ai * gYA(l); s.YA[1] = s.YA[2] = -ab * (2 / p) * gYA(l); s.YA[3] = aj * gYA(il);
  s.YB[0] = (2.0 / 3) * ai * ai * gYB(l);
  s.YB[1] = ab2 * (-4 / (p * p)) * gYB(l);
  s.YB[2] = ab2 * (4 * l * l / (p * p)) * gYB(il);
  s.YB[3] = -(2.0 / 3) * aj * aj * gYB(il);
  s.YC[0] = (4.0 / 3) * ai * ai * ai * gYC(l); s.YC[1] = s.YC[2] = ab3 * hYC(l);
  s.YC[3] = (4.0 / 3) * aj * aj * aj * gYC(il);
  auto gTerms = [&](double* c, double (*g)(double)) {
    c[0] = (2.0 / 3) * ai * ai * g(l);
    c[1] = ab2 * (-4 / (p * p)) * g(l);
    c[2] = ab2 * (4 * l * l / (p * p)) * g(il);
    c[3] = -(2.0 / 3) * aj * aj * g(il);
  };
  gTerms(s.XG, gXG);
  gTerms(s.YG, gYG);
  s.YH[0] = (4.0 / 3) * ai * ai * ai * gYH(l);
  s.YH[1] = ab3 * (8 / (p * p * p)) * hYH(l);
  s.YH[2] = ab3 * (8 * l * l * l / (p * p * p)) * hYH(il);
  s.YH[3] = (4.0 / 3) * aj * aj * aj * gYH(il);
  s.XM[0] = (10.0 / 9) * ai * ai * ai * gXM(l);
  s.XM[1] = s.XM[2] = ab3m * (8 / (p * p * p)) * hXM(l);
  s.XM[3] = (10.0 / 9) * aj * aj * aj * gXM(il);
  s.YM[0] = (10.0 / 9) * ai * ai * ai * gYM(l);
  s.YM[1] = s.YM[2] = ab3m * (8 / (p * p * p)) * hYM(l);
  s.YM[3] = (10.0 / 9) * aj * aj * aj * gYM(il);
  return s;
}

// Regularised gap factors of docs/physics.md §2.2: f_X = 1/(xi + delta), f_Y = ln f_X if f_X > 1 else 0.
struct GapFactors {
  double fX, fY;
};
inline GapFactors gapFactors(double xi, double delta) {
  const double fX = 1.0 / (xi + delta);
  return {fX, fX > 1.0 ? std::log(fX) : 0.0};
}

// The four resistance scalars that build R_FU blocks, already multiplied by their gap factor
// (lubrication) or by the dashpot coefficients c_n, c_t (docs/physics.md §3.6).
struct ResistanceScalars {
  double XA[4], YA[4], YB[4], YC[4];
};
inline ResistanceScalars scaledResistance(const PairScalars& g, double cX, double cY) {
  ResistanceScalars r{};
  for (int k = 0; k < 4; ++k) {
    r.XA[k] = cX * g.XA[k];
    r.YA[k] = cY * g.YA[k];
    r.YB[k] = cY * g.YB[k];
    r.YC[k] = cY * g.YC[k];
  }
  return r;
}

// The 6x6 sub-block (alpha, beta) of the 12x12 pair block of docs/physics.md §2.4, DOF order (U, Omega):
//   [ XA P + YA Q     -YB_{beta alpha} N ]
//   [ YB_{alpha beta} N      YC Q        ]
inline Eigen::Matrix<double, 6, 6> subBlock6(const ResistanceScalars& s, const Vec3& n, int alpha, int beta) {
  const int k = index(alpha, beta), kt = index(beta, alpha);
  const Mat3 P = n * n.transpose(), Q = Mat3::Identity() - P, N = crossMatrix(n);
  Eigen::Matrix<double, 6, 6> b;
  b.topLeftCorner<3, 3>() = s.XA[k] * P + s.YA[k] * Q;
  b.topRightCorner<3, 3>() = -s.YB[kt] * N;
  b.bottomLeftCorner<3, 3>() = s.YB[k] * N;
  b.bottomRightCorner<3, 3>() = s.YC[k] * Q;
  return b;
}

// The in-plane 3x3 sub-block (u_x, u_z, omega_y) of a monolayer pair, docs/physics.md §2.8 (n_y = 0).
inline Eigen::Matrix3d subBlock3(const ResistanceScalars& s, const Vec3& n, int alpha, int beta) {
  const int k = index(alpha, beta), kt = index(beta, alpha);
  const double nx = n.x(), nz = n.z(), sx = -nz, sz = nx;
  Eigen::Matrix3d b;
  const double cross = (s.XA[k] - s.YA[k]) * nx * nz;
  b << s.XA[k] * nx * nx + s.YA[k] * nz * nz, cross, s.YB[kt] * sx,
       cross, s.XA[k] * nz * nz + s.YA[k] * nx * nx, s.YB[kt] * sz,
       s.YB[k] * sx, s.YB[k] * sz, s.YC[k];
  return b;
}

// Sub-block of a pair for D unknowns per particle (3: monolayer, 6: 3D).
template <int D>
inline Eigen::Matrix<double, D, D> subBlock(const ResistanceScalars& s, const Vec3& n, int alpha, int beta) {
  if constexpr (D == 3) {
    return subBlock3(s, n, alpha, beta);
  } else {
    return subBlock6(s, n, alpha, beta);
  }
}

// Squeeze-only ("normal") model: only the XA terms survive (docs/physics.md §2.4).
inline ResistanceScalars squeezeOnly(ResistanceScalars r) {
  for (int k = 0; k < 4; ++k) r.YA[k] = r.YB[k] = r.YC[k] = 0.0;
  return r;
}

// Forces and torques on a lubricated pair from the imposed strain, R_FE : E (docs/physics.md §2.6).
struct PairWrench {
  Vec3 Fi, Ti, Fj, Tj;
};
inline PairWrench strainWrench(const PairScalars& g, GapFactors f, const Vec3& n, const Mat3& E, bool tangential) {
  const Vec3 e = E * n;
  const double enn = n.dot(e);
  const double xi = f.fX * (g.XG[0] + g.XG[2]), xj = f.fX * (g.XG[1] + g.XG[3]);
  PairWrench w{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  if (!tangential) {
    w.Fi = xi * enn * n;
    w.Fj = xj * enn * n;
    return w;
  }
  const double yi = f.fY * (g.YG[0] + g.YG[2]), yj = f.fY * (g.YG[1] + g.YG[3]);
  const Vec3 exn = e.cross(n);
  w.Fi = (xi - 2 * yi) * enn * n + 2 * yi * e;
  w.Fj = (xj - 2 * yj) * enn * n + 2 * yj * e;
  w.Ti = -2 * f.fY * (g.YH[0] + g.YH[2]) * exn;
  w.Tj = -2 * f.fY * (g.YH[1] + g.YH[3]) * exn;
  return w;
}

}  // namespace thicket::lub
