// The doorway to CHOLMOD: supernodal Cholesky, symbolic analysis reused while the pattern is unchanged,
// all right-hand sides solved together on one factor (docs/physics.md §4.3).
#include <cholmod.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "engine/linalg/solver.h"

namespace thicket {

namespace {

// The lower triangle of A(p,p) for an upper-triangle pattern of A and an ordering p (A(p,p)_kl = A_p[k]p[l]),
// rows sorted in each column, and where each of A's entries lands in it.
struct PermutedLower {
  std::vector<int> colptr, rowidx, slot;
};
PermutedLower permutedLower(const SparsePattern& p, const std::vector<int>& perm) {
  const int n = p.n, nnz = p.nnz();
  std::vector<int> inv(n);
  for (int k = 0; k < n; ++k) inv[perm[k]] = k;
  // entry e = (r, c), r <= c, goes to row max, column min of (inv[r], inv[c])
  std::vector<int> colOf(nnz), rowOf(nnz);
  PermutedLower m;
  m.colptr.assign(n + 1, 0);
  for (int c = 0; c < n; ++c)
    for (int e = p.colptr[c]; e < p.colptr[c + 1]; ++e) {
      const int a = inv[p.rowidx[e]], b = inv[c];
      colOf[e] = std::min(a, b);
      rowOf[e] = std::max(a, b);
      ++m.colptr[colOf[e] + 1];
    }
  for (int c = 0; c < n; ++c) m.colptr[c + 1] += m.colptr[c];
  std::vector<int> order(nnz), fill(m.colptr.begin(), m.colptr.end() - 1);
  for (int e = 0; e < nnz; ++e) order[fill[colOf[e]]++] = e;
  m.rowidx.resize(nnz);
  m.slot.resize(nnz);
  for (int c = 0; c < n; ++c) {
    std::sort(order.begin() + m.colptr[c], order.begin() + m.colptr[c + 1],
              [&](int x, int y) { return rowOf[x] < rowOf[y]; });
    for (int q = m.colptr[c]; q < m.colptr[c + 1]; ++q) {
      m.rowidx[q] = rowOf[order[q]];
      m.slot[order[q]] = q;
    }
  }
  return m;
}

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

  // Supernodal (the default): CHOLMOD's ordering is computed once per pattern, and the matrix is handed over
  // already permuted, as the lower triangle, with the natural ordering. cholmod_factorize then factorises it
  // as it is; given the upper triangle and an ordering it forms A(p,p) by two transposes at every
  // factorisation (5 % of an S2 step). The same factor (tests/test_solver.cpp).
  void analyze(const SparsePattern& p) override {
    release();
    a_ = cholmod_allocate_sparse(p.n, p.n, p.nnz(), 1, 1, 1, CHOLMOD_REAL, &c_);  // upper triangle
    if (!a_) throw std::runtime_error("CHOLMOD could not allocate the matrix");
    std::memcpy(a_->p, p.colptr.data(), sizeof(int) * (p.n + 1));
    std::memcpy(a_->i, p.rowidx.data(), sizeof(int) * p.nnz());
    std::memset(a_->x, 0, sizeof(double) * p.nnz());
    l_ = cholmod_analyze(a_, &c_);
    if (!l_) throw std::runtime_error("CHOLMOD symbolic analysis failed");
    if (!l_->is_super) return;  // simplicial: CHOLMOD's own path
    const int n = p.n;
    const int* perm = static_cast<const int*>(l_->Perm);
    perm_.assign(perm, perm + n);
    const PermutedLower c = permutedLower(p, perm_);
    slot_ = c.slot;
    lower_ = cholmod_allocate_sparse(n, n, p.nnz(), 1, 1, -1, CHOLMOD_REAL, &c_);
    if (!lower_) throw std::runtime_error("CHOLMOD could not allocate the matrix");
    std::memcpy(lower_->p, c.colptr.data(), sizeof(int) * (n + 1));
    std::memcpy(lower_->i, c.rowidx.data(), sizeof(int) * p.nnz());
    std::memset(lower_->x, 0, sizeof(double) * p.nnz());
    cholmod_free_factor(&l_, &c_);
    cholmod_free_sparse(&a_, &c_);  // lower_ replaces the upper triangle from here on
    // the same supernode settings, no reordering (the workspace stays c_'s own)
    const int nmethods = c_.nmethods, ordering = c_.method[0].ordering, postorder = c_.postorder;
    c_.nmethods = 1;
    c_.method[0].ordering = CHOLMOD_NATURAL;
    c_.postorder = 0;
    l_ = cholmod_analyze(lower_, &c_);
    c_.nmethods = nmethods;
    c_.method[0].ordering = ordering;
    c_.postorder = postorder;
    if (!l_) throw std::runtime_error("CHOLMOD symbolic analysis failed");
  }

  bool factorize(const std::vector<double>& values) override {
    cholmod_sparse* m = a_;
    if (lower_) {
      double* x = static_cast<double*>(lower_->x);
      for (std::size_t e = 0; e < values.size(); ++e) x[slot_[e]] = values[e];
      m = lower_;
    } else {
      std::memcpy(a_->x, values.data(), sizeof(double) * values.size());
    }
    const int ok = cholmod_factorize(m, l_, &c_);
    return ok && c_.status == CHOLMOD_OK && l_->minor == l_->n;
  }

  void solve(const double* rhs, double* x, int ncols) override {
    const int n = static_cast<int>(l_->n);
    if (!b_ || static_cast<int>(b_->ncol) != ncols) {
      if (b_) cholmod_free_dense(&b_, &c_);
      b_ = cholmod_allocate_dense(n, ncols, n, CHOLMOD_REAL, &c_);
    }
    double* b = static_cast<double*>(b_->x);
    if (lower_) {  // C y = b(p) with C = A(p,p); x(p) = y
      for (int c = 0; c < ncols; ++c)
        for (int k = 0; k < n; ++k) b[c * n + k] = rhs[c * n + perm_[k]];
    } else {
      std::memcpy(b, rhs, sizeof(double) * n * ncols);
    }
    if (!cholmod_solve2(CHOLMOD_A, l_, b_, nullptr, &x_, nullptr, &y_, &e_, &c_))
      throw std::runtime_error("CHOLMOD solve failed");
    const double* y = static_cast<const double*>(x_->x);
    if (lower_) {
      for (int c = 0; c < ncols; ++c)
        for (int k = 0; k < n; ++k) x[c * n + perm_[k]] = y[c * n + k];
    } else {
      std::memcpy(x, y, sizeof(double) * n * ncols);
    }
  }

  std::string name() const override { return "cholmod-" + options_.method + "-" + options_.ordering; }
  std::unique_ptr<LinearSolver> fresh() const override { return std::make_unique<CholmodSolver>(options_); }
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
    if (lower_) cholmod_free_sparse(&lower_, &c_);
    perm_.clear();
    slot_.clear();
    if (b_) cholmod_free_dense(&b_, &c_);
    if (x_) cholmod_free_dense(&x_, &c_);
    if (y_) cholmod_free_dense(&y_, &c_);
    if (e_) cholmod_free_dense(&e_, &c_);
  }

  CholmodOptions options_;
  cholmod_common c_{};
  cholmod_sparse* a_ = nullptr;      // upper triangle: CHOLMOD's own path (simplicial)
  cholmod_sparse* lower_ = nullptr;  // supernodal: A(p,p), lower triangle (analyze)
  std::vector<int> perm_, slot_;     // CHOLMOD's ordering p; position of each upper entry in lower_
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
