// Assembly of R_FU into a block-sparse upper-triangular compressed-column matrix (docs/physics.md §2.4, §2.5;
// LF_DEM stores the lower triangle, §4.2, which CHOLMOD transposes at every factorisation). The pattern is
// that of the pair list (explicit zeros for idle pairs), so it and the symbolic
// factorisation live as long as the list; each step writes values into precomputed slots.
#pragma once
#include <vector>

#include <Eigen/Core>

#include "engine/linalg/sparse_pattern.h"
#include "engine/physics/pairs.h"

namespace thicket {

// Block column j holds, for every pair (i, j) with i < j in ascending i, the D x D block of rows of i, then
// the upper part of the diagonal block of j.
template <int D>
struct BlockLayout {
  SparsePattern pattern;
  std::vector<int> pairRank;   // position of pair k among the pairs (i, j) of its second particle j
  std::vector<int> incoming;   // per particle j: the number of pairs (i, j) with i < j

  static BlockLayout build(const PairList& pairs, int n);
  // entry (row D j + r, column D j + k), r <= k
  int diagEntry(int j, int r, int k) const { return pattern.colptr[D * j + k] + D * incoming[j] + r; }
  // entry (row D i + r, column D j + k) of the pair (i, j) with the given rank in column j
  int pairEntry(int j, int rank, int r, int k) const { return pattern.colptr[D * j + k] + D * rank + r; }
};

template <int D>
using Block = Eigen::Matrix<double, D, D>;

// Reusable per-pair buffers of the assembly.
template <int D>
struct AssemblyScratch {
  std::vector<Block<D>> diagFirst, diagSecond;
};

// R_FU values for the layout's pattern (TBB: pair blocks in parallel, then per-particle gathers): the one-body
// drag (m.drag), lubrication and dashpots from the pair set, and the implicit springs of m.springStep.
template <int D>
void assembleResistance(const BlockLayout<D>& layout, const PairSet& pairs, const std::vector<double>& radius,
                        const Model& m, std::vector<double>& values, AssemblyScratch<D>& scratch);

// The dense R_FU built serially from the same pair set (test oracle).
template <int D>
Eigen::MatrixXd denseResistance(const PairSet& pairs, const std::vector<double>& radius, const Model& m);

// The R_FU scalars of listed pair k: its lubrication or dashpot, plus a contact's implicit spring
// (springShare of it: the stress takes half, the springs at mid-step).
lub::ResistanceScalars pairResistance(const PairSet& pairs, int k, const std::vector<double>& radius, const Model& m,
                                      double springShare = 1.0);

}  // namespace thicket
