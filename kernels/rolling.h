// Rolling friction (docs/physics.md §3.8; Singh, Ness, Seto, de Pablo and Jaeger, PRL 2020; LF_DEM
// Contact.cpp calcRollingVelocities, incrementRollingDisplacement, frictionlaw_standard): a rolling spring
// on the relative rolling displacement of a contact and a Coulomb-like cap on its force. Pure functions.
#pragma once
#include "kernels/contact.h"
#include "kernels/friction.h"

namespace thicket::rolling {

// Where the cap applies: "load": |F_r| <= mu_r times the sliding cap's normal load (F_n, or F_n - F0 under
// LF_DEM's critical-load cap) on every frictional contact, the rolling stretch cleared while a contact is
// frictionless; "lfdem": LF_DEM HEAD, capped at mu_r F_n under the Coulomb law only, uncapped under the
// critical load law, the stretch kept through frictionless spells (it only acts in states 2 and 3).
enum class Cap { kLoad, kLfdem };

struct Parameters {
  double mu = 0.0;  // mu_r (0: off, nothing tracked)
  double kr = 0.0;  // rolling stiffness (raw; the spring is kr abar)
  Cap cap = Cap::kLoad;
  bool on() const { return mu > 0.0; }
};

// Pair rolling states, streamed beside the contact states.
enum State : int { kNotRolling = 0, kRollingLocked = 1, kRollingSliding = 2 };

// The relative rolling velocity of j on i: 2 a_ij (W_j - W_i) x n with the reduced radius a_ij = a_i a_j/(a_i +
// a_j) (Luding 2008's definition with LF_DEM's factor 2). The displacement is its time integral, not projected
// on the tangent plane, as in LF_DEM.
inline Vec3 rollingVelocity(const Vec3& n, double ai, double aj, const Vec3& Wi, const Vec3& Wj) {
  return 2.0 * ai * aj / (ai + aj) * (Wj - Wi).cross(n);
}

struct Result {
  Vec3 stretch = Vec3::Zero();  // kept for the next step
  Vec3 force = Vec3::Zero();    // the rolling force F_r (its torques: kernels below); zero unless it acts
  int state = kNotRolling;
};

// The rolling spring of one contact in friction state `contactState` (after the friction law), spring
// normal force fn, given the stretch after its increment.
inline Result rollingLaw(const Parameters& r, const friction::Parameters& f, Vec3 stretch, double abar, double fn,
                         int contactState) {
  Result out;
  const bool acts = contactState >= contact::kLocked;
  if (!acts) {
    if (r.cap == Cap::kLfdem) out.stretch = stretch;
    return out;
  }
  const double k = r.kr * abar;
  Vec3 force = k * stretch;
  const bool capped = r.cap == Cap::kLoad || f.law == friction::Law::kCoulomb;
  const double cap = r.cap == Cap::kLoad ? friction::frictionCap(f, fn, r.mu) : r.mu * (fn > 0 ? fn : 0.0);
  out.state = kRollingLocked;
  if (capped) {
    const double size = force.norm();
    if (size > cap) {
      stretch *= size > 0 ? cap / size : 0.0;
      force = k * stretch;
      out.state = kRollingSliding;
    }
  }
  out.stretch = stretch;
  out.force = force;
  return out;
}

// Torques of a rolling force F_r: T_i = a_i n x F_r, T_j = -a_j n x F_r (no force).
inline void rollingTorques(const Vec3& n, double ai, double aj, const Vec3& fr, Vec3& Ti, Vec3& Tj) {
  const Vec3 t = n.cross(fr);
  Ti = ai * t;
  Tj = -aj * t;
}

}  // namespace thicket::rolling
