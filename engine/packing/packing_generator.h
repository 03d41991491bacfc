// Random non-overlapping bidisperse packings: random placement, then FIRE minimisation of a soft
// harmonic overlap energy on slightly inflated radii, until every real gap is open; dense packings are
// then compressed in small affine steps, each relaxed the same way.
#pragma once
#include <cstdint>

#include "engine/core/limits.h"
#include "engine/core/particles.h"

namespace thicket {

struct PackingRequest {
  int dimension = 2;
  int n = 500;
  double phi = 0.78;        // area (2D) or volume (3D) fraction
  double sizeRatio = 1.4;   // radii 1 and sizeRatio
  bool numberMixing = false;       // false: equal area/volume fractions of both sizes
  double numberFractionLarge = 0.5;  // with numberMixing
  std::uint64_t seed = 1;
};

// Throws InputError for out-of-range requests, std::runtime_error if the minimisation does not converge.
Packing generatePacking(const PackingRequest& request);

// The number of large particles the mixing rule gives.
int largeCount(const PackingRequest& request);

}  // namespace thicket
