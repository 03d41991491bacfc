// R_FU x = b for the two velocity columns of an evaluation (contact forces, unit rate), by one of two
// strategies (docs/physics.md §4.3): a Cholesky factor made at every evaluation on a symbolic analysis kept
// while the pattern lasts, or conjugate gradients (solver.linear = "cg"; block Jacobi or block DILU,
// solver.preconditioner) with that factorisation as the fallback of a solve that misses its tolerance. Owns
// the solvers and their per-pattern state.
#pragma once
#include <memory>
#include <vector>

#include "engine/core/timing.h"
#include "engine/linalg/dilu_cg.h"
#include "engine/linalg/pcg.h"
#include "engine/linalg/solver.h"
#include "engine/linalg/sparse_pattern.h"

namespace thicket {

// Conjugate gradients preconditioned by the diagonal blocks or by block DILU (Eisenstat's trick): no
// Cholesky factorisation while each solve meets the tolerance within maxIterations; one that does not is
// redone by a Cholesky factorisation in the same evaluation. The only state carried from step to step is the
// warm start (kept in the checkpoint), so a resumed run continues bit for bit.
struct IterativeSolve {
  bool enabled = false;
  bool dilu = false;  // preconditioned by block DILU (engine/linalg/dilu_cg.h), else by block Jacobi
  double tolerance = 1e-8;  // ||b - R x|| / ||b|| per right-hand side
  int maxIterations = 2000;
};

struct SolverCounts {
  long factorisations = 0, iterativeSolves = 0, iterations = 0, fallbacks = 0;
};

template <int D>
class VelocitySolver {
 public:
  VelocitySolver(std::unique_ptr<LinearSolver> direct, Timers* timers) : direct_(std::move(direct)), timers_(timers) {}

  void setIterative(const IterativeSolve& s) { iterative_ = s; }
  bool iterative() const { return iterative_.enabled; }
  // A new pattern: nothing analysed yet, the conjugate-gradient copy stale.
  void newPattern() { analysed_ = csrCurrent_ = false; }
  // A new pattern whose symbolic analysis was done ahead, on this solver (engine/physics/list_ahead.h).
  void adoptAnalysed(std::unique_ptr<LinearSolver> analysed);
  // A solver with the same options and nothing analysed, for a list built ahead (nullptr: none).
  std::unique_ptr<LinearSolver> fresh() const { return direct_->fresh(); }

  // Before an evaluation: the symbolic analysis of a new pattern, when the factor is the strategy.
  void prepare(const SparsePattern& p) {
    if (!analysed_ && !iterative_.enabled) analyse(p);  // conjugate gradients analyse only to fall back
  }
  bool factorize(const std::vector<double>& values);
  void solve(const std::vector<double>& rhs, std::vector<double>& x, int ncols);
  // Both columns by the iterative strategy with its fallback, or by a new factor. false: not positive definite.
  bool solveColumns(const SparsePattern& p, const std::vector<double>& values, const std::vector<double>& rhs,
                    std::vector<double>& x);

  double factorNonzeros() const { return direct_->factorNonzeros(); }
  const SolverCounts& counts() const { return counts_; }
  long analyses() const { return analyses_; }
  void setAnalyses(long n) { analyses_ = n; }

 private:
  void analyse(const SparsePattern& p);
  bool solveByCg(const SparsePattern& p, const std::vector<double>& values, const std::vector<double>& rhs,
                 std::vector<double>& x);

  std::unique_ptr<LinearSolver> direct_;
  Timers* timers_;
  bool analysed_ = false;
  long analyses_ = 0;
  IterativeSolve iterative_;
  std::unique_ptr<LinearSolver> jacobi_;
  std::unique_ptr<DiluConjugateGradients> dilu_;
  SymmetricCsr csr_;
  bool csrCurrent_ = false;
  PcgScratch pcg_;
  SolverCounts counts_;
};

}  // namespace thicket
