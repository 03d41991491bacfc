#include "engine/physics/velocity_solver.h"

#include <algorithm>
#include <cmath>

#include "engine/linalg/block_jacobi.h"

namespace thicket {

template <int D>
void VelocitySolver<D>::adoptAnalysed(std::unique_ptr<LinearSolver> analysed) {
  direct_ = std::move(analysed);
  analysed_ = true;
  csrCurrent_ = false;
  ++analyses_;
}

template <int D>
void VelocitySolver<D>::analyse(const SparsePattern& p) {
  Timers::Scope t(timers_, Region::kAnalysis);
  direct_->analyze(p);
  analysed_ = true;
  ++analyses_;
}

template <int D>
bool VelocitySolver<D>::factorize(const std::vector<double>& values) {
  Timers::Scope t(timers_, Region::kFactorisation);
  ++counts_.factorisations;
  return direct_->factorize(values);
}

template <int D>
void VelocitySolver<D>::solve(const std::vector<double>& rhs, std::vector<double>& x, int ncols) {
  Timers::Scope t(timers_, Region::kSolve);
  x.resize(rhs.size());
  direct_->solve(rhs.data(), x.data(), ncols);
}

template <int D>
bool VelocitySolver<D>::solveByCg(const SparsePattern& p, const std::vector<double>& values,
                                  const std::vector<double>& rhs, std::vector<double>& x) {
  Timers::Scope t(timers_, Region::kIterative);
  const bool dilu = iterative_.dilu;
  if (!csrCurrent_) {
    csr_ = SymmetricCsr::fromUpper(p, D);
    if (dilu) {
      if (!dilu_) dilu_ = makeDiluConjugateGradients(D);
      dilu_->analyze(csr_);
    } else {
      if (!jacobi_) jacobi_ = makeBlockJacobi(D);
      jacobi_->analyze(p);
    }
    csrCurrent_ = true;
  }
  if (dilu ? !dilu_->factorize(values) : !jacobi_->factorize(values)) return false;  // a pivot block not positive definite
  // x holds the previous evaluation's solution (kept in the checkpoint): the velocities change by little
  // from one step to the next, so starting from them saves iterations at the same tolerance
  const bool warm = x.size() == rhs.size() && std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
  x.resize(rhs.size());
  const PcgResult r = dilu ? dilu_->solve(rhs.data(), x.data(), 2, iterative_.tolerance, iterative_.maxIterations, warm)
                           : preconditionedCg(csr_, values, *jacobi_, rhs.data(), x.data(), 2, iterative_.tolerance,
                                              iterative_.maxIterations, pcg_, warm);
  ++counts_.iterativeSolves;
  counts_.iterations += r.iterations;
  return r.converged;
}

template <int D>
bool VelocitySolver<D>::solveColumns(const SparsePattern& p, const std::vector<double>& values,
                                     const std::vector<double>& rhs, std::vector<double>& x) {
  if (iterative_.enabled) {
    if (solveByCg(p, values, rhs, x)) return true;
    ++counts_.fallbacks;  // redo this evaluation's solve by Cholesky
    if (!analysed_) analyse(p);
  }
  if (!factorize(values)) return false;
  solve(rhs, x, 2);
  return true;
}

template class VelocitySolver<3>;
template class VelocitySolver<6>;

}  // namespace thicket
