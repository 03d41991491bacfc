// Conjugate gradients for R_FU x = b (docs/physics.md §4.3 solves it by Cholesky; here to a stated tolerance).
// The preconditioner is any LinearSolver; runs use the 6 x 6 diagonal blocks (solver.linear = "cg",
// engine/linalg/block_jacobi.h), which in 3D needs about a hundred iterations but no factorisation. All columns
// iterate in lockstep so that each preconditioner application
// is one multi-column solve. A column stops when ||b - A x||_2 <= tolerance ||b||_2.
// The products and sums run on TBB over fixed chunks added in chunk order: the same bits at any thread count.
#pragma once
#include <vector>

#include "engine/linalg/sparse_pattern.h"
#include "engine/linalg/solver.h"

namespace thicket {

struct PcgResult {
  bool converged = false;
  int iterations = 0;         // largest over the columns (0: the preconditioner alone was enough)
  double worstResidual = 0;   // largest ||b - A x|| / ||b|| at the end
};

// Both triangles of a symmetric matrix stored as its upper triangle on a pattern (compressed columns), in
// compressed block rows of `block` x `block` blocks (a particle's unknowns): block row i lists its block
// columns in ascending order, and `source` gives, for each value in that order (blocks one after another,
// each column-major), its position in the upper-triangle values. One column index serves a whole block,
// and the product sums each row in ascending column order, as a scalar row-by-row product would.
struct SymmetricCsr {
  int n = 0;      // scalar rows
  int block = 1;  // rows and columns per block
  std::vector<int> rowptr, col, source;  // rowptr and col count blocks; source counts values
  // Throws std::logic_error when the rows of one block row do not share whole blocks of columns.
  static SymmetricCsr fromUpper(const SparsePattern& pattern, int block = 1);
  int nnz() const { return static_cast<int>(source.size()); }
};

struct PcgScratch {
  std::vector<double> full;  // the matrix values in SymmetricCsr order
  std::vector<double> r, z, p, q;
};

// y = A x for ncols columns (n x ncols, column-major); `full` holds the values in SymmetricCsr order.
void symmetricMultiply(const SymmetricCsr& a, const std::vector<double>& full, const double* x, double* y,
                       int ncols);

// Solves A x = b (n x ncols, column-major), A given by its upper-triangle values on the pattern behind
// `a`; `preconditioner` applies an approximate inverse (an earlier factor, or block Jacobi). The iteration
// starts from x as given when `startFromX` (a warm start: the previous step's solution), else from M^-1 b.
PcgResult preconditionedCg(const SymmetricCsr& a, const std::vector<double>& upperValues,
                           LinearSolver& preconditioner, const double* b, double* x, int ncols, double tolerance,
                           int maxIterations, PcgScratch& scratch, bool startFromX = false);

}  // namespace thicket
