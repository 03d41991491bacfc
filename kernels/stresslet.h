// Per-pair stress contributions (docs/physics.md §2.7, §5.1; LF_DEM Lubrication.cpp addMEStresslet,
// addGUStresslet; Stress.cpp). Traces are kept, as LF_DEM does.
#pragma once
#include "kernels/lubrication.h"

namespace thicket::stresslet {

// What a stresslet function returns: the whole tensor (Whole, the default) or its x z entry alone
// (ShearEntry: all the stress controller reads between records), from the same formulas.
struct Whole {
  using T = Mat3;
  static Mat3 zero() { return Mat3::Zero(); }
  static Mat3 outer(const Vec3& n) { return n * n.transpose(); }
  static Mat3 sym(const Vec3& a, const Vec3& b) { return symOuter(a, b); }
};
struct ShearEntry {
  using T = double;
  static double zero() { return 0.0; }
  static double outer(const Vec3& n) { return n.x() * n.z(); }
  static double sym(const Vec3& a, const Vec3& b) { return 0.5 * (a.x() * b.z() + a.z() * b.x()); }
};

// R_SE : E of one lubricated pair, S_i^E + S_j^E (docs/physics.md §2.7, strain term).
template <class O = Whole>
inline typename O::T strainStresslet(const lub::PairScalars& g, lub::GapFactors f, const Vec3& n, const Mat3& E,
                                     bool tangential) {
  const Vec3 e = E * n;
  const double enn = n.dot(e);
  const typename O::T P = O::outer(n);
  const double xm = f.fX * (g.XM[0] + g.XM[1] + g.XM[2] + g.XM[3]);
  typename O::T s = 1.5 * xm * enn * P;
  if (tangential) {
    const double ym = f.fY * (g.YM[0] + g.YM[1] + g.YM[2] + g.YM[3]);
    s += 2 * ym * (O::sym(n, e) - enn * P);
  }
  return s;
}

// -R_SU . (U - U_inf) of one lubricated pair, S_i^U + S_j^U, from non-affine velocities (docs/physics.md §2.7).
// useYH picks the Jeffrey-Onishi Y^H rotational coupling (paper); false picks Y^M as LF_DEM HEAD does.
template <class O = Whole>
inline typename O::T velocityStresslet(const lub::PairScalars& g, lub::GapFactors f, const Vec3& n, const Vec3& ui,
                                       const Vec3& wi, const Vec3& uj, const Vec3& wj, bool tangential, bool useYH) {
  const typename O::T P = O::outer(n);
  const double nui = n.dot(ui), nuj = n.dot(uj);
  // rows: particle whose stresslet it is (i: 11,12; j: 21,22); summed over both particles
  const double xgi = f.fX * (g.XG[0] + g.XG[2]), xgj = f.fX * (g.XG[1] + g.XG[3]);
  typename O::T s = -(xgi * nui + xgj * nuj) * P;
  if (!tangential) return s;
  const double ygi = f.fY * (g.YG[0] + g.YG[2]), ygj = f.fY * (g.YG[1] + g.YG[3]);
  const double* K = useYH ? g.YH : g.YM;
  const double ki = f.fY * (K[0] + K[2]), kj = f.fY * (K[1] + K[3]);
  s -= 2 * (ygi * (O::sym(n, ui) - nui * P) + ygj * (O::sym(n, uj) - nuj * P));
  s -= 2 * (ki * O::sym(n, wi.cross(n)) + kj * O::sym(n, wj.cross(n)));
  return s;
}

// Contact stress of a pair, sym(r_ij (x) F_i) with r_ij = x_j - x_i and F_i the force on i (docs/physics.md §5.1).
template <class O = Whole>
inline typename O::T contactStress(const Vec3& rij, const Vec3& Fi) {
  return O::sym(rij, Fi);
}

}  // namespace thicket::stresslet
