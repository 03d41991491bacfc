// Per-pair state in struct-of-arrays form, and the pair kernel that refreshes it after every move:
// geometry, contact state, lubrication on/off and its gap factors (docs/physics.md §2.1, §3.1, §4.10 step 7).
#pragma once
#include <cstdint>
#include <vector>

#include "engine/core/model.h"
#include "engine/physics/neighbors.h"
#include "kernels/contact.h"
#include "kernels/contact_force.h"
#include "kernels/lubrication.h"

namespace thicket {

// What a listed pair does in the current configuration.
enum class PairKind : std::uint8_t { kIdle = 0, kLubrication = 1, kContact = 2 };

struct PairSet {
  PairList list;
  std::vector<lub::PairScalars> scalars;  // geometric coefficients, fixed by the radii
  std::vector<Vec3> rij, normal;          // minimum-image separation x_j - x_i and its direction
  std::vector<double> gap;                // reduced gap xi = 2 r/(a_i + a_j) - 2
  std::vector<int> zOffset;               // image of j used (docs/physics.md §4.8)
  std::vector<PairKind> kind;
  std::vector<int> state;                 // contact state label 0..3 (docs/physics.md §3.4)
  std::vector<lub::GapFactors> factors;   // f_X, f_Y (lubrication pairs)
  std::vector<lub::ResistanceScalars> resistance;  // scalars of the R_FU blocks (zero when idle)
  std::vector<Vec3> stretch;              // tangential stretch xi_t (carried across steps and rebuilds)
  std::vector<Vec3> tangential;           // tangential spring force on i (state >= 2), zero otherwise
  std::vector<double> normalForce;        // the normal spring's F_n (contacts), zero otherwise
  std::vector<Vec3> contactForce;         // the spring force on i, -F_n n + tangential (kernels/contact_force.h)
  std::vector<double> repulsion;          // the repulsion F_R of pairs in range (kernels/repulsion.h); empty when off
  // rolling friction (kernels/rolling.h), all empty when off: the rolling stretch (carried across steps and
  // rebuilds), the rolling force F_r and the rolling state of each pair
  std::vector<Vec3> rollingStretch, rolling;
  std::vector<int> rollingState;

  int size() const { return list.size(); }
};

// Installs a new pair list, carrying state, stretch and previous geometry of pairs present in the old one;
// the per-step fields are refreshed by the next updatePairs.
void installPairList(PairSet& pairs, PairList list, const std::vector<double>& radius);

// The step just taken, for the tangential stretch increment of contacts that were already in contact:
// xi_t = base + v_t dt with v_t from the total velocities and the geometry before the move (docs/physics.md §3.3).
struct PairMotion {
  const std::vector<Vec3>* U = nullptr;  // total velocities at the pre-move positions
  const std::vector<Vec3>* W = nullptr;  // total angular velocities
  double shearRate = 0, dt = 0;
  const std::vector<Vec3>* base = nullptr;  // stretch to increment (default: the pair set's own)
};

// The pair kernel over all listed pairs (TBB parallel): stretch increment (with a motion), then geometry,
// contact state, springs and friction law, lubrication factors and resistance scalars, from the positions.
void updatePairs(PairSet& pairs, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                 const Model& m, const PairMotion* motion = nullptr);

// The stored contact forces (normalForce, contactForce, repulsion) again from the gaps and tangential forces
// of a pair set read back from a checkpoint, which does not hold them.
void restoreContactForces(PairSet& pairs, const std::vector<double>& radius, const Model& m);

// Largest overlap -xi over contacts (0 when none).
double maxOverlap(const PairSet& pairs);

}  // namespace thicket
