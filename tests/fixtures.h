// Small packings and pair sets for the unit and oracle tests.
#pragma once
#include <algorithm>

#include "engine/physics/dynamics.h"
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

// The resistance matrix of a squeezed 3D packing of n spheres at phi = 0.55 (6 x 6 blocks, pairs near contact):
// its upper-triangle pattern and values, for the solver tests.
struct Resistance {
  SparsePattern pattern;
  std::vector<double> values;
};
inline Resistance squeezedResistance3D(int n) {
  Dynamics<6> dyn(squeezedPacking(3, n, 0.55, 0.985), Model{}, makeCholmodSolver(), 0.3);
  dyn.assemble();
  return {dyn.layout().pattern, dyn.matrixValues()};
}

inline int countKind(const PairSet& s, PairKind k) {
  return static_cast<int>(std::count(s.kind.begin(), s.kind.end(), k));
}

}  // namespace thicket::fixture
