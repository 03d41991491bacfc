// Tangential contact forces: the Cundall-Strack stretch, the Coulomb cap and the critical load model
// (docs/physics.md §3.3-§3.5; LF_DEM Contact.cpp incrementTangentialDisplacement, calcContactSpringForce,
// frictionlaw_criticalload, frictionlaw_standard; the paper's Methods). Pure functions.
#pragma once
#include "kernels/contact.h"

namespace thicket::friction {

enum class Law { kCriticalLoad, kCoulomb };
enum class Cap { kMuFn, kMuFnMinusF0 };  // paper: mu F_n; LF_DEM HEAD: mu (F_n - F0)

struct Parameters {
  Law law = Law::kCriticalLoad;
  Cap cap = Cap::kMuFn;
  double mu = 1.0;         // static: a locked contact slides when its spring force exceeds mu F_n
  double muDynamic = -1;   // dynamic: a sliding contact is held at muDynamic F_n (LF_DEM's mu_dynamic); < 0: mu
  double dynamicMu() const { return muDynamic < 0 ? mu : muDynamic; }
  double kt = 1000.0;  // tangential stiffness (raw; the spring is kt abar)
  double f0 = 1.0;     // critical load (1 in the internal force unit)
};

// Relative tangential velocity at the contact point of j with respect to i, on the tangent plane of n:
//   dv = (U_j + dV_LE - U_i) - (a_i W_i + a_j W_j) x n,  v_t = dv - (dv.n) n   (docs/physics.md §3.3)
inline Vec3 slidingVelocity(const Vec3& n, double ai, double aj, const Vec3& Ui, const Vec3& Wi,
                            const Vec3& UjImage, const Vec3& Wj) {
  const Vec3 dv = (UjImage - Ui) - (ai * Wi + aj * Wj).cross(n);
  return dv - dv.dot(n) * n;
}

struct TangentialResult {
  Vec3 stretch;  // the stretch kept for the next step
  Vec3 force;    // tangential force on i (on j: minus this)
  int state;     // contact state label (docs/physics.md §3.4)
};

// The Coulomb cap on the tangential spring force for a spring normal force fn and a friction coefficient mu:
// mu F_n, or mu (F_n - F0) under the critical load model with LF_DEM's cap; never negative.
inline double frictionCap(const Parameters& p, double fn, double mu) {
  const double load = p.law == Law::kCriticalLoad && p.cap == Cap::kMuFnMinusF0 ? fn - p.f0 : fn;
  return mu * (load > 0 ? load : 0.0);
}

// Projects the stretch on the tangent plane of the new normal and applies the friction law to the spring
// normal force fn (dashpot excluded). A contact locked before slides when its spring force exceeds mu F_n,
// any other when it exceeds muDynamic F_n; a sliding one is held at muDynamic F_n (docs/physics.md §3.4).
inline TangentialResult frictionLaw(const Parameters& p, Vec3 stretch, const Vec3& n, double abar, double fn,
                                    int previousState = contact::kLocked) {
  if (p.law == Law::kCriticalLoad && fn < p.f0) return {Vec3::Zero(), Vec3::Zero(), contact::kFrictionless};
  stretch -= stretch.dot(n) * n;
  const double k = p.kt * abar;
  Vec3 ft = k * stretch;
  const double held = frictionCap(p, fn, p.dynamicMu());
  const double threshold = previousState == contact::kLocked ? frictionCap(p, fn, p.mu) : held;
  const double size = ft.norm();
  if (size > threshold) {
    const double s = size > 0 ? held / size : 0.0;
    stretch *= s;
    return {stretch, k * stretch, contact::kSliding};
  }
  return {stretch, ft, contact::kLocked};
}

// The label a sliding contact gets when the law is applied once more to its capped spring force ft, as
// LF_DEM does in the zero-length step before it writes its output files (docs/physics-choices.md): sliding
// when |ft|^2 exceeds the squared dynamic cap, locked otherwise; which one is decided by round-off.
inline int reappliedState(const Parameters& p, const Vec3& ft, double fn) {
  if (p.law == Law::kCriticalLoad && fn < p.f0) return contact::kFrictionless;
  const double cap = frictionCap(p, fn, p.dynamicMu());
  return ft.squaredNorm() > cap * cap ? contact::kSliding : contact::kLocked;
}

// Torques on i and j from a tangential force ft on i at the contact point: T_i = a_i n x ft, T_j = a_j n x ft
// (same sign for both; docs/physics.md §3.5).
inline void contactTorques(const Vec3& n, double ai, double aj, const Vec3& ft, Vec3& Ti, Vec3& Tj) {
  const Vec3 nxf = n.cross(ft);
  Ti = ai * nxf;
  Tj = aj * nxf;
}

}  // namespace thicket::friction
