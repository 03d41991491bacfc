// The contact force of one pair: the normal spring and the tangential spring under the friction law
// (docs/physics.md §3.1-§3.5). The pair kernel (engine/physics/pairs.cpp) evaluates it once per evaluation
// and stores it; the forces, the stress, the records and the analyzer read the stored values. A new contact
// law goes in here (docs/extending.md).
#pragma once
#include "kernels/contact.h"
#include "kernels/friction.h"
#include "kernels/repulsion.h"
#include "kernels/rolling.h"

namespace thicket::contact {

// The laws of a contact, chosen once per run (engine/core/model.h).
struct Laws {
  double kn = 0;                    // normal stiffness (raw; the spring is kn abar)
  bool friction = false;            // tangential springs and the friction law (mu > 0)
  friction::Parameters tangential;  // law, cap, mu, kt, F0
  repulsion::Parameters repulsion;  // the repulsive-force model's non-contact force (off by default)
  rolling::Parameters rolling;      // rolling friction (off by default)
};

struct Force {
  double normal = 0;                   // the normal spring's F_n (repulsive > 0; the dashpot is not in it)
  Vec3 tangential = Vec3::Zero();      // tangential spring force on i (locked or sliding), zero otherwise
  Vec3 stretch = Vec3::Zero();         // the tangential stretch kept for the next step
  int state = kFrictionless;           // the contact's label (docs/physics.md §3.4)
  Vec3 rolling = Vec3::Zero();         // the rolling force F_r (torques only), zero unless it acts
  Vec3 rollingStretch = Vec3::Zero();  // the rolling stretch kept for the next step
  int rollingState = rolling::kNotRolling;
  // The spring force on i (on j: minus this); n points from i to j.
  Vec3 onI(const Vec3& n) const { return -normal * n + tangential; }
};

// One contact at reduced gap xi <= 0 with normal n, given the tangential and rolling stretches after their
// increments and its state at the previous evaluation.
inline Force evaluateContact(const Laws& laws, double abar, double xi, const Vec3& n, const Vec3& stretch,
                             int previousState, const Vec3& rollingStretch = Vec3::Zero()) {
  Force f;
  f.normal = normalSpringForce(laws.kn, abar, xi);
  if (!laws.friction) return f;
  const friction::TangentialResult r = friction::frictionLaw(laws.tangential, stretch, n, abar, f.normal, previousState);
  f.stretch = r.stretch;
  f.tangential = r.state >= kLocked ? r.force : Vec3::Zero();
  f.state = r.state;
  if (!laws.rolling.on()) return f;
  const rolling::Result q = rolling::rollingLaw(laws.rolling, laws.tangential, rollingStretch, abar, f.normal, f.state);
  f.rolling = q.force;
  f.rollingStretch = q.stretch;
  f.rollingState = q.state;
  return f;
}

}  // namespace thicket::contact
