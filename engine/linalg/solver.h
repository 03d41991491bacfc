// The linear solver behind one small interface: CHOLMOD (the only file that includes cholmod.h is
// solver_cholmod.cpp) for runs, Eigen's dense Cholesky for tests.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/linalg/sparse_pattern.h"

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
  // A new solver with the same options, nothing analysed (the next pair list's analysis is done on it
  // ahead of the switch, engine/physics/dynamics.h); nullptr: this solver cannot be duplicated.
  virtual std::unique_ptr<LinearSolver> fresh() const { return nullptr; }
  // Entries of the last factor (CHOLMOD's nnz(L); 0 when unknown) and the symbolic analyses' fill choice.
  virtual double factorNonzeros() const { return 0; }
  // A preconditioner that acts on each block of rows alone (block Jacobi) gives its block size, and then
  // solveRows applies it to the scalar rows [lo, hi) (whole blocks) of one column, as solve does. 0: the
  // solve couples all rows (a factor), and solveRows is not available.
  virtual int localBlock() const { return 0; }
  virtual void solveRows(const double* rhs, double* x, int lo, int hi) const {
    throw std::logic_error(name() + ": not a block-local preconditioner");
  }
};

struct CholmodOptions {
  std::string method = "supernodal";  // "supernodal", "simplicial" or "auto" (CHOLMOD chooses by flops/nnz)
  std::string ordering = "default";   // "default" (CHOLMOD: AMD, METIS too if AMD fills badly), "amd", "metis", "nesdis"
  double relax = 1.0;                 // supernode amalgamation: CHOLMOD's nrelax x relax, zrelax[1,2] x relax
};
std::unique_ptr<LinearSolver> makeCholmodSolver(const CholmodOptions& options = {});
std::unique_ptr<LinearSolver> makeDenseSolver();

// "CHOLMOD x.y.z" for --version.
std::string cholmodVersion();

}  // namespace thicket
