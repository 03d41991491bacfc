#include "engine/linalg/dilu_cg.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/core/parallel.h"
#include "engine/linalg/cpu_features.h"

namespace thicket {
namespace {

// Rows per block in the iteration's vectors: whole vector registers (6 as 4 + 4), so that a block just
// written by a sweep is read back as the same pieces (store-to-load forwarding; a block's neighbours in
// spatial order are recent). The padding rows stay zero.
constexpr int padded(int b) { return b == 1 ? 1 : (b + 3) / 4 * 4; }

// One column-major B x B block M on vectors of P rows (rows B .. P - 1 are padding). No zero-filled local
// arrays: the compiler turns those into a string store (rep stos), which costs more than a block's product.
// u = M v: the columns in pairs, then the pairs' sums in order (a chain of B/2 + 1 dependent adds, not B:
// in a sweep each row waits on the rows just before it, so the chain, not the arithmetic, sets the pace).
template <int B, int P>
[[gnu::always_inline]] inline void setProduct(const double* m, const double* v, double* u) {
  constexpr int Q = (B + 1) / 2;
  double pair[Q][B];
  for (int c = 0; c + 1 < B; c += 2)
    for (int r = 0; r < B; ++r) pair[c / 2][r] = m[c * B + r] * v[c] + m[(c + 1) * B + r] * v[c + 1];
  if (B % 2)
    for (int r = 0; r < B; ++r) pair[Q - 1][r] = m[(B - 1) * B + r] * v[B - 1];
  for (int r = 0; r < B; ++r) u[r] = pair[0][r];
  for (int q = 1; q < Q; ++q)
    for (int r = 0; r < B; ++r) u[r] += pair[q][r];
  for (int r = B; r < P; ++r) u[r] = 0;
}
template <int B>
[[gnu::always_inline]] inline void addProduct(const double* m, const double* v, double* s) {  // s += M v
  double u[B];
  setProduct<B, B>(m, v, u);
  for (int r = 0; r < B; ++r) s[r] += u[r];
}

// s = sum over the blocks e in [lo, hi) of M_e x_col(e), Cols columns of W doubles per block apart by P: two
// running sums (even and odd e), joined at the end, so that consecutive blocks' products do not wait on
// each other.
template <int B, int Cols, int P, int W>
[[gnu::always_inline]] inline void gatherProducts(const double* blocks, const int* col, int lo, int hi, const double* x,
                                                  double (&s)[Cols][P]) {
  constexpr int BB = B * B;
  if (hi - lo < 2) {
    for (int k = 0; k < Cols; ++k) {
      if (hi > lo)
        setProduct<B, P>(blocks + static_cast<std::size_t>(lo) * BB, x + col[lo] * W + k * P, s[k]);
      else
        for (int r = 0; r < P; ++r) s[k][r] = 0;
    }
    return;
  }
  double odd[Cols][P];
  for (int k = 0; k < Cols; ++k) {
    setProduct<B, P>(blocks + static_cast<std::size_t>(lo) * BB, x + col[lo] * W + k * P, s[k]);
    setProduct<B, P>(blocks + static_cast<std::size_t>(lo + 1) * BB, x + col[lo + 1] * W + k * P, odd[k]);
  }
  int e = lo + 2;
  for (; e + 1 < hi; e += 2)
    for (int k = 0; k < Cols; ++k) {
      addProduct<B>(blocks + static_cast<std::size_t>(e) * BB, x + col[e] * W + k * P, s[k]);
      addProduct<B>(blocks + static_cast<std::size_t>(e + 1) * BB, x + col[e + 1] * W + k * P, odd[k]);
    }
  if (e < hi)
    for (int k = 0; k < Cols; ++k) addProduct<B>(blocks + static_cast<std::size_t>(e) * BB, x + col[e] * W + k * P, s[k]);
  for (int k = 0; k < Cols; ++k)
    for (int r = 0; r < B; ++r) s[k][r] += odd[k][r];
}

template <int B, int Cols>
struct Sweeps {
  static constexpr int P = padded(B), BB = B * B, W = Cols * P;  // W: doubles per block of a vector
  int blocks;
  // the blocks left of the diagonal, rows ascending (lowerStart[i] ... lowerStart[i + 1] - 1), and those right
  // of it in the order the backward sweep reads them, rows descending (upperStart[blocks - 1 - i] ...): each
  // sweep reads its blocks and their columns in ascending memory order
  const int *lowerStart, *lowerCol, *upperStart, *upperCol;
  const double *lower, *upper, *pivotInverse;

  // t = E^-T v = (P + L^T)^-1 v: rows from the last, each the blocks right of its diagonal.
  [[gnu::always_inline]] inline void backward(const double* v, double* t) const {
    for (int i = blocks - 1; i >= 0; --i) {
      double s[Cols][P];
      const int row = blocks - 1 - i;
      gatherProducts<B, Cols, P, W>(upper, upperCol, upperStart[row], upperStart[row + 1], t, s);
      for (int k = 0; k < Cols; ++k) {
        for (int r = 0; r < B; ++r) s[k][r] = v[i * W + k * P + r] - s[k][r];
        setProduct<B, P>(pivotInverse + static_cast<std::size_t>(i) * BB, s[k], t + i * W + k * P);
      }
    }
  }

  // y = E^-1 w = (P + L)^-1 w with w = v + K t computed per block (K = D - 2P, kept per block in kDiag), and
  // q = t + y; returns v.q per column in `pq` (over P lanes per block, added in order at the end).
  [[gnu::always_inline]] inline void forwardProduct(const double* v, const double* t, const double* kDiag, double* y,
                                                    double* q, double* pq) const {
    double acc[Cols][P] = {};
    for (int i = 0; i < blocks; ++i) {
      double s[Cols][P];
      gatherProducts<B, Cols, P, W>(lower, lowerCol, lowerStart[i], lowerStart[i + 1], y, s);
      for (int k = 0; k < Cols; ++k) {
        double w[P];
        setProduct<B, P>(kDiag + static_cast<std::size_t>(i) * BB, t + i * W + k * P, w);
        for (int r = 0; r < B; ++r) s[k][r] = (v[i * W + k * P + r] + w[r]) - s[k][r];
      }
      for (int k = 0; k < Cols; ++k) {
        double* yi = y + i * W + k * P;
        setProduct<B, P>(pivotInverse + static_cast<std::size_t>(i) * BB, s[k], yi);
        for (int r = 0; r < P; ++r) {
          const double qr = t[i * W + k * P + r] + yi[r];
          q[i * W + k * P + r] = qr;
          acc[k][r] += v[i * W + k * P + r] * qr;
        }
      }
    }
    for (int k = 0; k < Cols; ++k) {
      pq[k] = 0;
      for (int r = 0; r < P; ++r) pq[k] += acc[k][r];
    }
  }

  // x += alpha p, r -= alpha q, z = P r (pivot: the pivots), with r.r and r.z per column; each dot over
  // P lanes per block, the lanes added in order at the end (a fixed order, vectorised).
  [[gnu::always_inline]] inline void update(const double* alpha, const double* pivot, double* x, double* r, double* z,
                                            const double* p, const double* q, double* rr, double* rz) const {
    double accRR[Cols][P] = {}, accRZ[Cols][P] = {};
    for (int i = 0; i < blocks; ++i)
      for (int k = 0; k < Cols; ++k) {
        const std::size_t at = static_cast<std::size_t>(i) * W + k * P;
        for (int c = 0; c < P; ++c) {
          x[at + c] += alpha[k] * p[at + c];
          r[at + c] -= alpha[k] * q[at + c];
          accRR[k][c] += r[at + c] * r[at + c];
        }
        setProduct<B, P>(pivot + static_cast<std::size_t>(i) * BB, r + at, z + at);
        for (int c = 0; c < P; ++c) accRZ[k][c] += r[at + c] * z[at + c];
      }
    for (int k = 0; k < Cols; ++k) {
      rr[k] = rz[k] = 0;
      for (int c = 0; c < P; ++c) {
        rr[k] += accRR[k][c];
        rz[k] += accRZ[k][c];
      }
    }
  }

  // p = z + beta p
  [[gnu::always_inline]] inline void direction(const double* beta, const double* z, double* p) const {
    for (int i = 0; i < blocks; ++i)
      for (int k = 0; k < Cols; ++k) {
        const std::size_t at = static_cast<std::size_t>(i) * W + k * P;
        for (int c = 0; c < P; ++c) p[at + c] = z[at + c] + beta[k] * p[at + c];
      }
  }

  // y = E^-1 w, w given.
  [[gnu::always_inline]] inline void forward(const double* w, double* y) const {
    for (int i = 0; i < blocks; ++i) {
      double s[Cols][P];
      gatherProducts<B, Cols, P, W>(lower, lowerCol, lowerStart[i], lowerStart[i + 1], y, s);
      for (int k = 0; k < Cols; ++k) {
        for (int r = 0; r < B; ++r) s[k][r] = w[i * W + k * P + r] - s[k][r];
        setProduct<B, P>(pivotInverse + static_cast<std::size_t>(i) * BB, s[k], y + i * W + k * P);
      }
    }
  }
};

template <int B, int Cols>
void backwardPlain(const Sweeps<B, Cols>& s, const double* v, double* t) { s.backward(v, t); }
template <int B, int Cols>
void forwardPlain(const Sweeps<B, Cols>& s, const double* w, double* y) { s.forward(w, y); }
template <int B, int Cols>
void forwardProductPlain(const Sweeps<B, Cols>& s, const double* v, const double* t, const double* k, double* y,
                         double* q, double* pq) {
  s.forwardProduct(v, t, k, y, q, pq);
}
#if defined(__GNUC__) && defined(__x86_64__)
// The same sweeps compiled for AVX2 without FMA (as the product of engine/linalg/pcg.cpp): the same bits.
template <int B, int Cols>
__attribute__((target("avx2"))) void backwardAvx2(const Sweeps<B, Cols>& s, const double* v, double* t) {
  s.backward(v, t);
}
template <int B, int Cols>
__attribute__((target("avx2"))) void forwardAvx2(const Sweeps<B, Cols>& s, const double* w, double* y) {
  s.forward(w, y);
}
template <int B, int Cols>
__attribute__((target("avx2"))) void forwardProductAvx2(const Sweeps<B, Cols>& s, const double* v, const double* t,
                                                        const double* k, double* y, double* q, double* pq) {
  s.forwardProduct(v, t, k, y, q, pq);
}
template <int B, int Cols>
__attribute__((target("avx2"))) void updateAvx2(const Sweeps<B, Cols>& s, const double* alpha, const double* pivot,
                                                double* x, double* r, double* z, const double* p, const double* q,
                                                double* rr, double* rz) {
  s.update(alpha, pivot, x, r, z, p, q, rr, rz);
}
template <int B, int Cols>
__attribute__((target("avx2"))) void directionAvx2(const Sweeps<B, Cols>& s, const double* beta, const double* z,
                                                   double* p) {
  s.direction(beta, z, p);
}
#endif

template <int B>
class Dilu final : public DiluConjugateGradients {
  static constexpr int P = padded(B), BB = B * B;
  using Block = Eigen::Matrix<double, B, B>;
  using BlockMap = Eigen::Map<Block>;
  using ConstBlockMap = Eigen::Map<const Block>;

 public:
  void analyze(const SymmetricCsr& a) override {
    if (a.block != B) throw std::logic_error("DILU conjugate gradients: the matrix's block is not the solver's");
    a_ = &a;
    const int rows = a.n / B;
    diag_.assign(rows, -1);
    for (int i = 0; i < rows; ++i)
      for (int e = a.rowptr[i]; e < a.rowptr[i + 1]; ++e)
        if (a.col[e] == i) diag_[i] = e;
    for (int d : diag_)
      if (d < 0) throw std::logic_error("DILU conjugate gradients: a row without its diagonal block");
    lowerStart_.assign(rows + 1, 0);
    upperStart_.assign(rows + 1, 0);
    lowerCol_.clear();
    upperCol_.clear();
    lowerSource_.clear();
    upperSource_.clear();
    for (int i = 0; i < rows; ++i) {
      for (int e = a.rowptr[i]; e < diag_[i]; ++e) {
        lowerCol_.push_back(a.col[e]);
        lowerSource_.push_back(e);
      }
      lowerStart_[i + 1] = static_cast<int>(lowerCol_.size());
    }
    for (int i = rows - 1; i >= 0; --i) {
      for (int e = diag_[i] + 1; e < a.rowptr[i + 1]; ++e) {
        upperCol_.push_back(a.col[e]);
        upperSource_.push_back(e);
      }
      upperStart_[rows - i] = static_cast<int>(upperCol_.size());
    }
  }

  bool factorize(const std::vector<double>& upperValues) override {
    const SymmetricCsr& a = *a_;
    const int rows = a.n / B;
    full_.resize(a.nnz());
    parallelFor(0, a.nnz(), 2048, [&](const IndexRange& r) {
      for (int e = r.begin(); e != r.end(); ++e) full_[e] = upperValues[a.source[e]];
    });
    lower_.resize(lowerSource_.size() * BB);
    upper_.resize(upperSource_.size() * BB);
    auto copyBlocks = [&](const std::vector<int>& from, std::vector<double>& to) {
      parallelFor(0, static_cast<int>(from.size()), 256, [&](const IndexRange& r) {
        for (int q = r.begin(); q != r.end(); ++q)
          std::copy_n(full_.data() + static_cast<std::size_t>(from[q]) * BB, BB, to.data() + static_cast<std::size_t>(q) * BB);
      });
    };
    copyBlocks(lowerSource_, lower_);
    copyBlocks(upperSource_, upper_);
    pivotInverse_.resize(static_cast<std::size_t>(rows) * BB);
    pivot_.resize(pivotInverse_.size());
    kDiag_.resize(pivotInverse_.size());
    for (int i = 0; i < rows; ++i) {  // P_i = A_ii - sum_{j<i} A_ij P_j^-1 A_ij^T
      const ConstBlockMap aii(full_.data() + static_cast<std::size_t>(diag_[i]) * BB);
      Block d = aii;
      for (int e = a.rowptr[i]; e < diag_[i]; ++e) {
        const ConstBlockMap g(full_.data() + static_cast<std::size_t>(e) * BB);
        d.noalias() -= g * ConstBlockMap(pivotInverse_.data() + static_cast<std::size_t>(a.col[e]) * BB) * g.transpose();
      }
      d = 0.5 * (d + d.transpose());
      const Eigen::LLT<Block> llt(d);
      if (llt.info() != Eigen::Success) return false;
      BlockMap(pivotInverse_.data() + static_cast<std::size_t>(i) * BB) = llt.solve(Block::Identity());
      BlockMap(pivot_.data() + static_cast<std::size_t>(i) * BB) = d;
      BlockMap(kDiag_.data() + static_cast<std::size_t>(i) * BB) = aii - 2 * d;
    }
    return true;
  }

  PcgResult solve(const double* b, double* x, int ncols, double tolerance, int maxIterations, bool startFromX) override {
    if (ncols == 2) return solveColumns<2>(b, x, tolerance, maxIterations, startFromX);
    if (ncols == 1) return solveColumns<1>(b, x, tolerance, maxIterations, startFromX);
    throw std::logic_error("DILU conjugate gradients: 1 or 2 columns");
  }

 private:
  template <int Cols>
  PcgResult solveColumns(const double* b, double* x, double tolerance, int maxIterations, bool startFromX) {
    constexpr int W = Cols * P;
    const SymmetricCsr& a = *a_;
    const int rows = a.n / B;
    const std::size_t n = a.n, size = static_cast<std::size_t>(rows) * W;
    const Sweeps<B, Cols> sw{rows, lowerStart_.data(), lowerCol_.data(), upperStart_.data(), upperCol_.data(),
                             lower_.data(), upper_.data(), pivotInverse_.data()};
    const bool avx2 = hasAvx2();
    auto backward = [&](const double* v, double* t) {
#if defined(__GNUC__) && defined(__x86_64__)
      if (avx2) return backwardAvx2<B, Cols>(sw, v, t);
#endif
      backwardPlain<B, Cols>(sw, v, t);
    };
    auto forward = [&](const double* w, double* y) {
#if defined(__GNUC__) && defined(__x86_64__)
      if (avx2) return forwardAvx2<B, Cols>(sw, w, y);
#endif
      forwardPlain<B, Cols>(sw, w, y);
    };
    auto product = [&](const double* v, double* q, double* pq) {  // q = E^-1 A E^-T v, and v.q
      backward(v, t_.data());
#if defined(__GNUC__) && defined(__x86_64__)
      if (avx2) return forwardProductAvx2<B, Cols>(sw, v, t_.data(), kDiag_.data(), y_.data(), q, pq);
#endif
      forwardProductPlain<B, Cols>(sw, v, t_.data(), kDiag_.data(), y_.data(), q, pq);
    };
    for (auto* v : {&xt_, &r_, &z_, &p_, &q_, &t_, &y_}) v->assign(size, 0.0);
    auto pack = [&](const double* from, double* to) {  // column-major n x Cols into blocks
      for (int i = 0; i < rows; ++i)
        for (int k = 0; k < Cols; ++k)
          for (int r = 0; r < B; ++r) to[i * W + k * P + r] = from[k * n + B * i + r];
    };
    auto unpack = [&](const double* from, double* to) {
      for (int i = 0; i < rows; ++i)
        for (int k = 0; k < Cols; ++k)
          for (int r = 0; r < B; ++r) to[k * n + B * i + r] = from[i * W + k * P + r];
    };
    auto dots = [&](const double* u, const double* v, double* out) {  // serial, in row order
      for (int k = 0; k < Cols; ++k) out[k] = 0;
      for (int i = 0; i < rows; ++i)
        for (int k = 0; k < Cols; ++k)
          for (int r = 0; r < B; ++r) out[k] += u[i * W + k * P + r] * v[i * W + k * P + r];
    };
    // the true residual ||b - A x|| of x (column-major), per column
    std::vector<double>& trueResidual = product_;
    trueResidual.resize(n * Cols);
    auto residualNorms = [&](const double* xs, double* norms) {
      symmetricMultiply(a, full_, xs, trueResidual.data(), Cols);
      for (int k = 0; k < Cols; ++k) {
        double s = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const double d = b[k * n + i] - trueResidual[k * n + i];
          s += d * d;
        }
        norms[k] = std::sqrt(s);
      }
    };
    double bound[Cols], norm[Cols] = {}, target[Cols], rr[Cols], rz[Cols], pq[Cols];
    bool done[Cols];
    PcgResult result;
    for (int k = 0; k < Cols; ++k) {
      double s = 0;
      for (std::size_t i = 0; i < n; ++i) s += b[k * n + i] * b[k * n + i];
      bound[k] = tolerance * std::sqrt(s);
    }
    auto finish = [&](bool converged) {
      result.converged = converged;
      result.worstResidual = 0;
      for (int k = 0; k < Cols; ++k)
        if (bound[k] > 0) result.worstResidual = std::max(result.worstResidual, norm[k] * tolerance / bound[k]);
      return result;
    };
    if (startFromX) {  // the previous solution may already do
      residualNorms(x, norm);
      bool all = true;
      for (int k = 0; k < Cols; ++k) all = all && norm[k] <= bound[k];
      if (all) return finish(true);
    }
    // b~ = E^-1 b in r; x~ = E^T x (P x + L^T x: the blocks right of the diagonal), or 0
    pack(b, z_.data());
    forward(z_.data(), r_.data());
    dots(r_.data(), r_.data(), rr);
    for (int k = 0; k < Cols; ++k) {
      target[k] = tolerance * std::sqrt(rr[k]);  // on ||r~||, until a confirmation says otherwise
      done[k] = bound[k] == 0;                    // b = 0: x = 0
    }
    if (startFromX) {
      pack(x, p_.data());
      for (int i = 0; i < rows; ++i)
        for (int k = 0; k < Cols; ++k) {
          if (done[k]) continue;
          double s[P];
          setProduct<B, P>(pivot_.data() + static_cast<std::size_t>(i) * BB, p_.data() + i * W + k * P, s);
          for (int e = diag_[i] + 1; e < a.rowptr[i + 1]; ++e)
            addProduct<B>(full_.data() + static_cast<std::size_t>(e) * BB, p_.data() + a.col[e] * W + k * P, s);
          for (int r = 0; r < B; ++r) xt_[i * W + k * P + r] = s[r];
        }
      product(xt_.data(), q_.data(), pq);
      for (std::size_t i = 0; i < size; ++i) r_[i] -= q_[i];
      dots(r_.data(), r_.data(), rr);
    }
    auto precondition = [&] {  // z~ = P r~
      for (int i = 0; i < rows; ++i)
        for (int k = 0; k < Cols; ++k) {
          setProduct<B, P>(pivot_.data() + static_cast<std::size_t>(i) * BB, r_.data() + i * W + k * P, z_.data() + i * W + k * P);
        }
    };
    precondition();
    p_ = z_;
    dots(r_.data(), z_.data(), rz);
    // x = E^-T x~ into the caller's x, and whether every column meets its bound; a column that does not gets
    // a lower target for ||r~||, from the ratio of the two residuals just seen
    auto confirm = [&] {
      backward(xt_.data(), t_.data());
      unpack(t_.data(), x);
      residualNorms(x, norm);
      bool all = true;
      for (int k = 0; k < Cols; ++k) {
        done[k] = norm[k] <= bound[k];
        all = all && done[k];
        if (!done[k]) target[k] = 0.5 * std::sqrt(rr[k]) * bound[k] / std::max(norm[k], 1e-300);
      }
      return all;
    };
    for (int it = 1; it <= maxIterations; ++it) {
      result.iterations = it;
      product(p_.data(), q_.data(), pq);
      double alpha[Cols];
      for (int k = 0; k < Cols; ++k) {
        if (done[k]) {
          alpha[k] = 0;
          continue;
        }
        if (!(pq[k] > 0)) {  // not positive definite along p: the caller falls back
          confirm();
          return finish(false);
        }
        alpha[k] = rz[k] / pq[k];
      }
      double next[Cols];
#if defined(__GNUC__) && defined(__x86_64__)
      if (avx2)
        updateAvx2<B, Cols>(sw, alpha, pivot_.data(), xt_.data(), r_.data(), z_.data(), p_.data(), q_.data(), rr, next);
      else
#endif
        sw.update(alpha, pivot_.data(), xt_.data(), r_.data(), z_.data(), p_.data(), q_.data(), rr, next);
      bool all = true;
      for (int k = 0; k < Cols; ++k) all = all && (done[k] || std::sqrt(rr[k]) <= target[k]);
      if (all && confirm()) return finish(true);
      double beta[Cols];
      for (int k = 0; k < Cols; ++k) {
        beta[k] = done[k] ? 0.0 : next[k] / rz[k];
        if (!done[k]) rz[k] = next[k];
      }
#if defined(__GNUC__) && defined(__x86_64__)
      if (avx2)
        directionAvx2<B, Cols>(sw, beta, z_.data(), p_.data());
      else
#endif
        sw.direction(beta, z_.data(), p_.data());
    }
    confirm();
    return finish(false);
  }

  const SymmetricCsr* a_ = nullptr;
  std::vector<int> diag_;
  std::vector<int> lowerStart_, lowerCol_, lowerSource_, upperStart_, upperCol_, upperSource_;  // see Sweeps
  std::vector<double> full_, lower_, upper_, pivotInverse_, pivot_, kDiag_;
  std::vector<double> xt_, r_, z_, p_, q_, t_, y_;
  std::vector<double> product_;  // A x for the true residual  // the transformed iteration's vectors, in padded blocks
};

}  // namespace

std::unique_ptr<DiluConjugateGradients> makeDiluConjugateGradients(int block) {
  switch (block) {
    case 1: return std::make_unique<Dilu<1>>();
    case 3: return std::make_unique<Dilu<3>>();
    case 6: return std::make_unique<Dilu<6>>();
    default: throw std::logic_error("DILU conjugate gradients: block size must be 1, 3 or 6");
  }
}

}  // namespace thicket
