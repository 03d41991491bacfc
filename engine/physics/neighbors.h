// Cell list and pair list (docs/physics.md §4.9). A pair (i < j) is listed while r < cutoff(a_i, a_j) + skin, so
// the list (and the matrix pattern built on it) survives many steps; the physics decides per step which
// listed pairs are tracked (r < (2 + xi_max) abar).
#pragma once
#include <vector>

#include "engine/core/box.h"
#include "engine/core/particles.h"

namespace thicket {

struct CellGrid {
  int nx = 1, ny = 1, nz = 1;
  double hx = 0, hy = 0, hz = 0;
  std::vector<int> cellStart;      // size cells+1: particles of cell c are cellParticles[cellStart[c]..]
  std::vector<int> cellParticles;  // particle indices sorted by cell, ascending within a cell
  int cells() const { return nx * ny * nz; }
};

// Bins particles into cells of edge >= minEdge (parallel cell assignment, counting sort).
CellGrid buildCells(const Box& box, const std::vector<Vec3>& x, double minEdge);

// Pairs sorted by (first, second), first < second; touch lists give, per particle, the indices of the
// pairs it belongs to (ascending), for race-free gathers.
struct PairList {
  std::vector<int> first, second;
  std::vector<int> touchStart, touch;
  int size() const { return static_cast<int>(first.size()); }
};

// Pair-list criterion: r < rangeFactor * (a_i + a_j)/2 + skin.
struct PairCriterion {
  double rangeFactor = 2.5;  // 2 + xi_max
  double skin = 0.0;
  double cutoff(double ai, double aj) const { return rangeFactor * 0.5 * (ai + aj) + skin; }
};

// The TBB kernel: cell list, then candidate pairs per particle in parallel.
PairList buildPairList(const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                       const PairCriterion& c);
// The serial all-pairs reference (test oracle).
PairList buildPairListAllPairs(const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                               const PairCriterion& c);
// Fills touchStart/touch from first/second for n particles.
void buildTouchLists(PairList& p, int n);

// Largest overlap -xi over all pairs (brute force over the cell-list pairs), for import checks.
// Optionally the pair it occurs at.
double largestOverlap(const Packing& p, int* first = nullptr, int* second = nullptr);

}  // namespace thicket
