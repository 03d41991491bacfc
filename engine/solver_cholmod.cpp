// The doorway to CHOLMOD: supernodal Cholesky, symbolic analysis reused while the pattern is unchanged,
// all right-hand sides solved together on one factor (physics.md §4.3).
#include <cholmod.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "engine/solver.h"

namespace thicket {
namespace {

class CholmodSolver final : public LinearSolver {
 public:
  explicit CholmodSolver(const CholmodOptions& o) : options_(o) {
    cholmod_start(&c_);
    c_.supernodal = o.method == "simplicial" ? CHOLMOD_SIMPLICIAL : o.method == "auto" ? CHOLMOD_AUTO : CHOLMOD_SUPERNODAL;
    if (o.ordering != "default") {
      c_.nmethods = 1;
      c_.method[0].ordering = o.ordering == "metis" ? CHOLMOD_METIS : o.ordering == "nesdis" ? CHOLMOD_NESDIS : CHOLMOD_AMD;
      c_.postorder = 1;
    }
    if (o.relax != 1.0) {  // supernode amalgamation: bigger supernodes, more explicit zeros, fewer BLAS calls
      const double k = o.relax;
      c_.nrelax[0] = static_cast<size_t>(4 * k);
      c_.nrelax[1] = static_cast<size_t>(16 * k);
      c_.nrelax[2] = static_cast<size_t>(48 * k);
      c_.zrelax[1] = std::min(0.9, 0.1 * k);
      c_.zrelax[2] = std::min(0.9, 0.05 * k);
    }
    c_.print = 0;
    c_.error_handler = nullptr;
  }
  ~CholmodSolver() override {
    release();
    cholmod_finish(&c_);
  }

  void analyze(const SparsePattern& p) override {
    release();
    a_ = cholmod_allocate_sparse(p.n, p.n, p.nnz(), 1, 1, 1, CHOLMOD_REAL, &c_);  // upper triangle
    if (!a_) throw std::runtime_error("CHOLMOD could not allocate the matrix");
    std::memcpy(a_->p, p.colptr.data(), sizeof(int) * (p.n + 1));
    std::memcpy(a_->i, p.rowidx.data(), sizeof(int) * p.nnz());
    std::memset(a_->x, 0, sizeof(double) * p.nnz());
    l_ = cholmod_analyze(a_, &c_);
    if (!l_) throw std::runtime_error("CHOLMOD symbolic analysis failed");
  }

  bool factorize(const std::vector<double>& values) override {
    std::memcpy(a_->x, values.data(), sizeof(double) * values.size());
    const int ok = cholmod_factorize(a_, l_, &c_);
    return ok && c_.status == CHOLMOD_OK && l_->minor == l_->n;
  }

  void solve(const double* rhs, double* x, int ncols) override {
    const int n = static_cast<int>(a_->nrow);
    if (!b_ || static_cast<int>(b_->ncol) != ncols) {
      if (b_) cholmod_free_dense(&b_, &c_);
      b_ = cholmod_allocate_dense(n, ncols, n, CHOLMOD_REAL, &c_);
    }
    std::memcpy(b_->x, rhs, sizeof(double) * n * ncols);
    if (!cholmod_solve2(CHOLMOD_A, l_, b_, nullptr, &x_, nullptr, &y_, &e_, &c_))
      throw std::runtime_error("CHOLMOD solve failed");
    std::memcpy(x, x_->x, sizeof(double) * n * ncols);
  }

  std::string name() const override { return "cholmod-" + options_.method + "-" + options_.ordering; }
  double factorNonzeros() const override {
    if (!l_) return 0;
    if (l_->is_super) return static_cast<double>(l_->xsize);  // supernodal: entries stored, explicit zeros included
    double nz = 0;
    for (size_t j = 0; j < l_->n; ++j) nz += static_cast<const int*>(l_->nz)[j];
    return nz;
  }

 private:
  void release() {
    if (l_) cholmod_free_factor(&l_, &c_);
    if (a_) cholmod_free_sparse(&a_, &c_);
    if (b_) cholmod_free_dense(&b_, &c_);
    if (x_) cholmod_free_dense(&x_, &c_);
    if (y_) cholmod_free_dense(&y_, &c_);
    if (e_) cholmod_free_dense(&e_, &c_);
  }

  CholmodOptions options_;
  cholmod_common c_{};
  cholmod_sparse* a_ = nullptr;
  cholmod_factor* l_ = nullptr;
  cholmod_dense *b_ = nullptr, *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;
};

}  // namespace

std::unique_ptr<LinearSolver> makeCholmodSolver(const CholmodOptions& o) { return std::make_unique<CholmodSolver>(o); }

std::string cholmodVersion() {
  int v[3];
  cholmod_version(v);
  return "CHOLMOD " + std::to_string(v[0]) + "." + std::to_string(v[1]) + "." + std::to_string(v[2]);
}

}  // namespace thicket
