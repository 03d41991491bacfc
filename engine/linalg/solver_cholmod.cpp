// The doorway to CHOLMOD: supernodal Cholesky, symbolic analysis reused while the pattern is unchanged,
// all right-hand sides solved together on one factor (docs/physics.md §4.3).
#include <cholmod.h>

#include <Eigen/Core>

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

// L L^T x = b on a supernodal factor, NC right-hand sides, in place (b[c n + k]). Each supernode's rows of b
// are gathered into a dense block, solved there column by column and scattered back: the blocks of a 2D or
// small 3D system are a few columns wide, where CHOLMOD's BLAS call per block costs more than its flops. The
// same sums as CHOLMOD's solve in another order (round-off only; tests/test_solver.cpp against the dense
// reference).
template <int NC>
void supernodalSolve(const cholmod_factor& f, double* b, std::vector<double>& block) {
  const int* super = static_cast<const int*>(f.super);
  const int* pi = static_cast<const int*>(f.pi);
  const int* px = static_cast<const int*>(f.px);
  const int* rows = static_cast<const int*>(f.s);
  const double* lx = static_cast<const double*>(f.x);
  const int n = static_cast<int>(f.n), nsuper = static_cast<int>(f.nsuper);
  int tallest = 0;
  for (int s = 0; s < nsuper; ++s) tallest = std::max(tallest, pi[s + 1] - pi[s]);
  block.resize(static_cast<std::size_t>(NC) * tallest);
  for (int s = 0; s < nsuper; ++s) {  // forward, L y = b
    const int k1 = super[s], nscol = super[s + 1] - k1, nsrow = pi[s + 1] - pi[s];
    const int* r = rows + pi[s];
    const double* l = lx + px[s];
    double* w[NC];
    for (int c = 0; c < NC; ++c) {
      w[c] = block.data() + static_cast<std::size_t>(c) * nsrow;
      for (int i = 0; i < nsrow; ++i) w[c][i] = b[c * n + r[i]];
    }
    for (int j = 0; j < nscol; ++j, l += nsrow) {
      double y[NC];
      for (int c = 0; c < NC; ++c) y[c] = w[c][j] /= l[j];
      for (int i = j + 1; i < nsrow; ++i)
        for (int c = 0; c < NC; ++c) w[c][i] -= l[i] * y[c];
    }
    for (int c = 0; c < NC; ++c)
      for (int i = 0; i < nsrow; ++i) b[c * n + r[i]] = w[c][i];
  }
  for (int s = nsuper - 1; s >= 0; --s) {  // backward, L^T x = y
    const int k1 = super[s], nscol = super[s + 1] - k1, nsrow = pi[s + 1] - pi[s];
    const int* r = rows + pi[s];
    double* w[NC];
    for (int c = 0; c < NC; ++c) {
      w[c] = block.data() + static_cast<std::size_t>(c) * nsrow;
      for (int i = 0; i < nsrow; ++i) w[c][i] = b[c * n + r[i]];
    }
    for (int j = nscol - 1; j >= 0; --j) {
      const double* l = lx + px[s] + static_cast<std::size_t>(j) * nsrow;
      const Eigen::Map<const Eigen::VectorXd> below(l + j + 1, nsrow - j - 1);
      for (int c = 0; c < NC; ++c)
        w[c][j] = (w[c][j] - below.dot(Eigen::Map<const Eigen::VectorXd>(w[c] + j + 1, nsrow - j - 1))) / l[j];
    }
    for (int c = 0; c < NC; ++c)
      for (int j = 0; j < nscol; ++j) b[c * n + k1 + j] = w[c][j];
  }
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
    const int* order = static_cast<const int*>(l_->Perm);
    ownSolve_ = l_->is_super;  // and the order natural, as asked
    for (int k = 0; k < n; ++k) ownSolve_ = ownSolve_ && order[k] == k;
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
    if (ownSolve_ && (ncols == 1 || ncols == 2)) {  // C y = b(p) with C = A(p,p) = L L^T; x(p) = y
      work_.resize(static_cast<std::size_t>(n) * ncols);
      for (int c = 0; c < ncols; ++c)
        for (int k = 0; k < n; ++k) work_[c * n + k] = rhs[c * n + perm_[k]];
      ncols == 1 ? supernodalSolve<1>(*l_, work_.data(), block_) : supernodalSolve<2>(*l_, work_.data(), block_);
      for (int c = 0; c < ncols; ++c)
        for (int k = 0; k < n; ++k) x[c * n + perm_[k]] = work_[c * n + k];
      return;
    }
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
    ownSolve_ = false;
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
  std::vector<double> work_, block_;  // supernodalSolve's right-hand sides and a supernode's rows of them
  bool ownSolve_ = false;            // lower_'s factor is supernodal in the natural order: supernodalSolve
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

// This program's SuiteSparse_time, which takes the place of libsuitesparseconfig's for libcholmod.
// - Replaces: SuiteSparse_time, CHOLMOD's clock. The definition in the program wins over the library's at
//   symbol resolution, as GOMP_parallel does (engine/linalg/openmp_inline.h).
// - Why: Debian's CHOLMOD is built without NTIMER, so its supernodal factorisation reads the clock twice
//   around every BLAS call, for statistics alone (Common->CHOLMOD_CPU_*_TIME, which thicket never reads):
//   about 1 100 reads a step at 2D N = 500, 4 900 an S2 factorisation, 30 ns each on this paravirtualised
//   clock. Nothing else in CHOLMOD reads it (the GPU path, not built, times itself the same way).
// - What it does: returns 0, so those statistics read 0.
// - Gain: the 2D N = 500 factorisation 6-7 % faster, the whole run 3.7 % (docs/performance.md), the same bits.
// - If a library update breaks it: CholmodDoorway.StatisticsClockIsSkipped (tests/test_solver.cpp) fails.
extern "C" double SuiteSparse_time(void) { return 0.0; }
