// Assembly of R_FU into a block-sparse lower-triangular compressed-column matrix (physics.md §2.4, §2.5,
// §4.2). The pattern is that of the pair list (explicit zeros for idle pairs), so it and the symbolic
// factorisation live as long as the list; each step writes values into precomputed slots.
#pragma once
#include <vector>

#include <Eigen/Core>

#include "engine/pairs.h"

namespace thicket {

// Lower triangle in compressed-column form (0-based, rows sorted within a column).
struct SparsePattern {
  int n = 0;
  std::vector<int> colptr, rowidx;
  int nnz() const { return colptr.empty() ? 0 : colptr.back(); }
};

template <int D>
struct BlockLayout {
  SparsePattern pattern;
  std::vector<int> pairRank;  // position of pair k among the partners j > i of its first particle

  static BlockLayout build(const PairList& pairs, int n);
  int diagEntry(int i, int r, int k) const { return pattern.colptr[D * i + k] + (r - k); }
  int pairEntry(int i, int rank, int r, int k) const {
    return pattern.colptr[D * i + k] + (D - k) + D * rank + r;
  }
};

template <int D>
using Block = Eigen::Matrix<double, D, D>;

// Reusable per-pair buffers of the assembly.
template <int D>
struct AssemblyScratch {
  std::vector<Block<D>> diagFirst, diagSecond;
};

// R_FU values for the layout's pattern (TBB: pair blocks in parallel, then per-particle gathers).
template <int D>
void assembleResistance(const BlockLayout<D>& layout, const PairSet& pairs, const std::vector<double>& radius,
                        double drag, std::vector<double>& values, AssemblyScratch<D>& scratch);

// The dense R_FU built serially from the same pair set (test oracle).
template <int D>
Eigen::MatrixXd denseResistance(const PairSet& pairs, const std::vector<double>& radius, double drag);

}  // namespace thicket
