// Normal contact: spring and dashpot (docs/physics.md §3.1, §3.2, §3.6; LF_DEM Contact.cpp, ContactDashpot.cpp).
// Friction (tangential spring, Coulomb cap, critical load) is added by the friction kernels.
#pragma once
#include <cmath>

#include "kernels/lubrication.h"

namespace thicket::contact {

// Pair states (docs/physics.md §3.4): 0 no contact, 1 frictionless contact, 2 locked, 3 sliding.
enum State : int { kNone = 0, kFrictionless = 1, kLocked = 2, kSliding = 3 };

// Repulsive normal spring magnitude F_n = -kn abar^2 xi = kn abar delta (docs/physics.md §3.2).
// The force on i is -F_n n, on j +F_n n.
inline double normalSpringForce(double kn, double abar, double xi) { return -kn * abar * abar * xi; }

// Dashpot coefficients (docs/physics.md §3.6): c_n = 4 kn t_r (t_r > 0) or 1/delta (t_r <= 0, lubrication at
// contact); c_t = ln(1/delta) with tangential lubrication or friction, else 0. kn is the raw stiffness.
struct DashpotCoefficients {
  double cn, ct;
};
inline DashpotCoefficients dashpotCoefficients(double kn, double relaxationTime, double delta,
                                               bool tangentialLubrication, bool friction) {
  const double cn = relaxationTime > 0 ? 4.0 * kn * relaxationTime : 1.0 / delta;
  const double ct = (tangentialLubrication || friction) ? std::log(1.0 / delta) : 0.0;
  return {cn, ct};
}

// Dashpot force on i for the given velocities of i and of j's image (docs/physics.md §3.6, §5.1):
//   F_i = -A11 U_i - A12 U_j - YB11 n x W_i - YB21 n x W_j, with A = XA P + YA Q.  F_j = -F_i.
inline Vec3 dashpotForceOnI(const lub::ResistanceScalars& d, const Vec3& n, const Vec3& Ui, const Vec3& Wi,
                            const Vec3& Uj, const Vec3& Wj) {
  auto apply = [&](int k, const Vec3& v) {
    const double vn = n.dot(v);
    return Vec3(d.XA[k] * vn * n + d.YA[k] * (v - vn * n));
  };
  return -apply(0, Ui) - apply(1, Uj) - d.YB[0] * n.cross(Wi) - d.YB[2] * n.cross(Wj);
}

// Linearised backward-Euler springs (contact.springs = "implicit"). Over a step dt the normal spring force
// changes by -kn abar dt times the normal relative velocity and a locked tangential spring by kt abar dt
// times the contact-point sliding velocity (kernels/friction.h), both of the total motion. Moved to the
// left-hand side this is a dashpot of coefficients
//   c_n = kn abar dt,   c_t = kt abar dt (locked contacts only; 0 otherwise)
// on the relative velocity at the contact point, whose exact 12x12 block has the lubrication layout
// (docs/physics.md §2.4, index(alpha, beta) order 11, 12, 21, 22):
//   XA = c_n (1, -1, -1, 1),  YA = c_t (1, -1, -1, 1),  YB = c_t (-a_i, a_i, -a_j, a_j),
//   YC = c_t (a_i^2, a_i a_j, a_i a_j, a_j^2).
// Its force on i is dashpotForceOnI with these scalars, and its torques are exactly a_i n x F_i, a_j n x F_i.
struct SpringStep {
  double cn = 0, ct = 0;
};
inline lub::ResistanceScalars springStepResistance(const SpringStep& s, double ai, double aj) {
  lub::ResistanceScalars r{};
  const double sign[4] = {1.0, -1.0, -1.0, 1.0};
  for (int k = 0; k < 4; ++k) {
    r.XA[k] = s.cn * sign[k];
    r.YA[k] = s.ct * sign[k];
  }
  r.YB[0] = -s.ct * ai;
  r.YB[1] = s.ct * ai;
  r.YB[2] = -s.ct * aj;
  r.YB[3] = s.ct * aj;
  r.YC[0] = s.ct * ai * ai;
  r.YC[1] = r.YC[2] = s.ct * ai * aj;
  r.YC[3] = s.ct * aj * aj;
  return r;
}
// A contact's resistance scalars with its spring step added.
inline lub::ResistanceScalars withSpringStep(lub::ResistanceScalars r, const SpringStep& s, double ai, double aj) {
  if (s.cn == 0.0 && s.ct == 0.0) return r;
  const lub::ResistanceScalars k = springStepResistance(s, ai, aj);
  for (int c = 0; c < 4; ++c) {
    r.XA[c] += k.XA[c];
    r.YA[c] += k.YA[c];
    r.YB[c] += k.YB[c];
    r.YC[c] += k.YC[c];
  }
  return r;
}

}  // namespace thicket::contact
