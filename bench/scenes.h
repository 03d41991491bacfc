// The benchmark packings: S2 (2D, N = 2000, phi = 0.78) and S3 (3D, N = 3000, phi = 0.56), from fixed seeds.
#pragma once
#include "engine/packing/packing_generator.h"

namespace thicket::bench {

inline const Packing& scenePacking(int dimension) {
  static const Packing s2 = [] {
    PackingRequest q;
    q.dimension = 2; q.n = 2000; q.phi = 0.78; q.seed = 2;
    return generatePacking(q);
  }();
  static const Packing s3 = [] {
    PackingRequest q;
    q.dimension = 3; q.n = 3000; q.phi = 0.56; q.seed = 3;
    return generatePacking(q);
  }();
  return dimension == 2 ? s2 : s3;
}

}  // namespace thicket::bench
