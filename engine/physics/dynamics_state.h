// What determines the continuation of the dynamics (checkpoint.h5 keeps it; Dynamics::restoreState
// continues bit for bit from it).
#pragma once
#include <vector>

#include "engine/core/particles.h"
#include "engine/physics/pairs.h"

namespace thicket {

// The next pair list on its way (engine/physics/list_ahead.h): the steps until it replaces the current list (0:
// none), the positions and Lees-Edwards offset it is built from, and the non-affine motion and strain since.
struct ListAheadState {
  long steps = 0;
  std::vector<Vec3> x, drift;
  double offset = 0, strain = 0;
};

struct DynamicsState {
  Packing packing;
  double time = 0, strainSinceRebuild = 0, kn = 0, kt = 0;
  long rebuilds = 0, analyses = 0;
  std::vector<Vec3> drift;
  PairSet pairs;  // scalars and touch lists are rebuilt from the list and the radii
  ListAheadState lookahead;   // a resumed run builds the same list again
  std::vector<double> solution;  // the last velocity solve: the next conjugate-gradient solve starts from it
};

}  // namespace thicket
