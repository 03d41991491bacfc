// The bulk stress split of the stress controller (docs/physics.md §5.1, §5.2): Sigma = S0 + rate * S1, with S0
// rate-independent (contact springs and the velocities they cause) and S1 the stress per unit rate
// (imposed strain, the velocities it causes, dashpots of the affine motion, solvent). Internal units F0/a^2.
#pragma once
#include <vector>

#include "engine/physics/pairs.h"

namespace thicket {

struct StressSplit {
  Mat3 S0 = Mat3::Zero(), S1 = Mat3::Zero();
  Mat3 at(double rate) const { return S0 + rate * S1; }
};

// The same split by origin: lubrication stresslets, contacts (springs and dashpots), solvent.
struct StressParts {
  StressSplit hydro, contact;
  Mat3 solvent1 = Mat3::Zero();  // solvent stress per unit rate
};

// Non-affine velocities of the two columns: (uC, wC) caused by the contact forces, (uR, wR) per unit rate.
struct ColumnVelocities {
  std::vector<Vec3> uC, wC, uR, wR;
  void resize(int n) {
    uC.resize(n); wC.resize(n); uR.resize(n); wR.resize(n);
  }
};

// Per-pair contributions summed over fixed chunks of pairs in parallel, the chunks joined in chunk order
// (the same bits at any thread count). shearOnly: the x z entries alone (the others zero), which is all the
// stress controller reads between records (docs/performance.md).
StressSplit stressSplit(const PairSet& pairs, const Box& box, const std::vector<Vec3>& x,
                        const std::vector<double>& a, const Model& m, const ColumnVelocities& v, double fraction,
                        StressParts* parts = nullptr, bool shearOnly = false);

}  // namespace thicket
