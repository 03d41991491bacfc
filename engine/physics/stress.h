// The bulk stress split of the stress controller (docs/physics.md §5.1, §5.2): Sigma = S0 + rate * S1, with S0
// rate-independent (contact springs and the velocities they cause) and S1 the stress per unit rate
// (imposed strain, the velocities it causes, dashpots of the affine motion, solvent). Internal units F0/a^2.
#pragma once
#include <vector>

#include "engine/physics/forces.h"
#include "engine/physics/pairs.h"

namespace thicket {

struct StressSplit {
  Mat3 S0 = Mat3::Zero(), S1 = Mat3::Zero();
  Mat3 at(double rate) const { return S0 + rate * S1; }
};

// The same split by origin: lubrication stresslets, contacts (springs and dashpots), the repulsion's r (x) F_R
// (an S0 alone), solvent.
struct StressParts {
  StressSplit hydro, contact, repulsion;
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
// (the same bits at any thread count).
StressSplit stressSplit(const PairSet& pairs, const Box& box, const std::vector<Vec3>& x,
                        const std::vector<double>& a, const Model& m, const ColumnVelocities& v, double fraction,
                        StressParts* parts = nullptr);

// The x z entries alone, all that the stress controller reads between records. Every pair's stresslet is
// linear in its particles' velocities, so S0_xz = c0 + g . x_C and S1_xz = c1 + g . x_R, with x_C, x_R the
// solver's two solution columns and one coefficient vector g (D per particle) per origin; g and the
// constants need no velocity, so they are built before the solve, beside the factorisation
// (engine/physics/dynamics.cpp), and the stress after it is four dot products (docs/performance.md).
struct ShearFunctional {
  std::vector<double> hydro, contact;               // g by origin, in the solver's unknowns
  double hydro1 = 0, contact0 = 0, contact1 = 0;    // the constants, summed over pairs (hydro0 is 0)
  double repulsion0 = 0;                            // the repulsion's stresslet, summed over pairs
  WrenchBuffer pairs;                               // each pair's coefficients, before the gather
};
template <int D>
void buildShearFunctional(const PairSet& pairs, const Box& box, const std::vector<Vec3>& x,
                          const std::vector<double>& a, const Model& m, ShearFunctional& f);
// S0 and S1 with their x z entries from f and the columns, the others zero.
StressSplit shearStress(const ShearFunctional& f, const double* xC, const double* xR, int unknowns, const Box& box,
                        const Model& m, double fraction, StressParts* parts = nullptr);

}  // namespace thicket
