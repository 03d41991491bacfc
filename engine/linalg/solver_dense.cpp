// Eigen's dense Cholesky behind the solver interface: the oracle the CHOLMOD path is tested against.
#include <Eigen/Cholesky>

#include "engine/linalg/solver.h"

namespace thicket {
namespace {

class DenseSolver final : public LinearSolver {
 public:
  void analyze(const SparsePattern& p) override { pattern_ = p; }
  bool factorize(const std::vector<double>& values) override {
    const int n = pattern_.n;
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
    for (int c = 0; c < n; ++c)
      for (int e = pattern_.colptr[c]; e < pattern_.colptr[c + 1]; ++e) {
        m(pattern_.rowidx[e], c) = values[e];
        m(c, pattern_.rowidx[e]) = values[e];
      }
    llt_.compute(m);
    return llt_.info() == Eigen::Success;
  }
  void solve(const double* rhs, double* x, int ncols) override {
    const int n = pattern_.n;
    Eigen::Map<const Eigen::MatrixXd> b(rhs, n, ncols);
    Eigen::Map<Eigen::MatrixXd>(x, n, ncols) = llt_.solve(b);
  }
  std::string name() const override { return "eigen-dense-llt"; }

 private:
  SparsePattern pattern_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace

std::unique_ptr<LinearSolver> makeDenseSolver() { return std::make_unique<DenseSolver>(); }

}  // namespace thicket
