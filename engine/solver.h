// The linear solver behind one small interface: CHOLMOD (the only file that includes cholmod.h is
// solver_cholmod.cpp) for runs, Eigen's dense Cholesky for tests.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "engine/hydro.h"

namespace thicket {

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Symbolic analysis of a new pattern (upper triangle, compressed columns).
  virtual void analyze(const SparsePattern& pattern) = 0;
  // Numeric factorisation of values on the analysed pattern; false if the matrix is not positive definite.
  virtual bool factorize(const std::vector<double>& values) = 0;
  // Solves for ncols right-hand sides at once (column-major, n x ncols) on the current factor.
  virtual void solve(const double* rhs, double* x, int ncols) = 0;
  virtual std::string name() const = 0;
};

std::unique_ptr<LinearSolver> makeCholmodSolver();
std::unique_ptr<LinearSolver> makeDenseSolver();

// "CHOLMOD x.y.z" for --version.
std::string cholmodVersion();

}  // namespace thicket
