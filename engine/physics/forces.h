// Right-hand sides of the force balance (docs/physics.md §4.1, §4.4): the rate-independent contact column and
// the unit-rate column (R_FE : E plus the dashpot's -R^d U_inf). Pair wrenches are computed in parallel,
// then gathered per particle (race-free, independent of the thread count).
#pragma once
#include <vector>

#include "engine/physics/pairs.h"
#include "kernels/lubrication.h"

namespace thicket {

struct WrenchBuffer {
  std::vector<lub::PairWrench> pair;
  void resize(int n) { pair.resize(n); }
};

// Unit-rate imposed velocity at a wrapped position, u_inf = z x (docs/physics.md §0).
inline Vec3 unitAffineVelocity(const Vec3& x) { return Vec3(x.z(), 0.0, 0.0); }

void pairWrenches(const PairSet& pairs, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                  const Model& m, WrenchBuffer& contactCol, WrenchBuffer& rateCol);

// Gathers pair wrenches into an n*D right-hand side.
template <int D>
void gatherRightHandSide(const PairSet& pairs, const WrenchBuffer& w, int n, double* rhs);

}  // namespace thicket
