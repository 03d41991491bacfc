// Conjugate gradients preconditioned by an earlier Cholesky factor (physics.md §4.3 solves R_FU x = b by
// Cholesky; the matrix changes little from step to step, so the factor of a few steps ago is a near-exact
// preconditioner). All columns iterate in lockstep so that each preconditioner application is one
// multi-column triangular solve. A column stops when ||b - A x||_2 <= tolerance ||b||_2.
#pragma once
#include <vector>

#include "engine/hydro.h"
#include "engine/solver.h"

namespace thicket {

struct PcgResult {
  bool converged = false;
  int iterations = 0;         // largest over the columns (0: the preconditioner alone was enough)
  double worstResidual = 0;   // largest ||b - A x|| / ||b|| at the end
};

struct PcgScratch {
  std::vector<double> r, z, p, q;
};

// y = A x for a symmetric A stored as its upper triangle on `pattern` (compressed columns).
void symmetricUpperMultiply(const SparsePattern& pattern, const std::vector<double>& values, const double* x,
                            double* y);

// Solves A x = b (n x ncols, column-major) with `preconditioner` holding the factor of a nearby matrix.
PcgResult preconditionedCg(const SparsePattern& pattern, const std::vector<double>& values,
                           LinearSolver& preconditioner, const double* b, double* x, int ncols, double tolerance,
                           int maxIterations, PcgScratch& scratch);

}  // namespace thicket
