// Small packings and pair sets for the unit and oracle tests.
#pragma once
#include <algorithm>

#include "engine/physics/neighbors.h"
#include "engine/packing/packing_generator.h"
#include "engine/physics/pairs.h"

namespace thicket::fixture {

// A generated packing, then squeezed by `squeeze` (< 1) so that it holds contacts, lubricated and idle pairs.
inline Packing squeezedPacking(int dimension, int n, double phi, double squeeze, std::uint64_t seed = 3) {
  PackingRequest q;
  q.dimension = dimension;
  q.n = n;
  q.phi = phi;
  q.seed = seed;
  Packing p = generatePacking(q);
  for (auto& x : p.position) x *= squeeze;
  p.box.lx *= squeeze;
  p.box.ly *= squeeze;
  p.box.lz *= squeeze;
  p.box.offset = 0.37 * p.box.lx;  // a sheared image across the z boundary
  for (auto& x : p.position) p.box.wrap(x);
  return p;
}

inline PairSet pairSetFor(const Packing& p, const Model& m, double skin = 0.3) {
  PairCriterion c;
  c.rangeFactor = m.rangeFactor();
  c.skin = skin;
  PairSet s;
  installPairList(s, buildPairList(p.box, p.position, p.radius, c), p.radius);
  updatePairs(s, p.box, p.position, p.radius, m);
  return s;
}

inline int countKind(const PairSet& s, PairKind k) {
  return static_cast<int>(std::count(s.kind.begin(), s.kind.end(), k));
}

}  // namespace thicket::fixture
