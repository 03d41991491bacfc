#include "engine/linalg/pcg.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/core/parallel.h"
#include "engine/linalg/cpu_features.h"

namespace thicket {
namespace {

// Sums run over fixed chunks of whole block rows, about kChunk values each (engine/core/parallel.h:
// orderedReduce), added in chunk order: kChunk fixes the last bits of every conjugate-gradient solve (it is
// not a tuning knob); 3D runs from 86 particles have two chunks.
constexpr int kChunk = 512;
constexpr int kGrain = 256;  // rows per task of the product (any value gives the same bits)

void requireWholeBlocks(bool ok) {
  if (!ok) throw std::logic_error("symmetric CSR: the pattern is not made of whole blocks");
}

// u.w over [lo, hi), in ascending order.
double dotRange(const double* u, const double* w, int lo, int hi) {
  double sum = 0;
  for (int i = lo; i < hi; ++i) sum += u[i] * w[i];
  return sum;
}

}  // namespace

SymmetricCsr SymmetricCsr::fromUpper(const SparsePattern& pattern, int block) {
  requireWholeBlocks(block >= 1 && pattern.n % block == 0);
  // the scalar rows of both triangles first, each in ascending column order
  const int n = pattern.n;
  std::vector<int> rowptr(n + 1, 0);
  for (int j = 0; j < n; ++j)
    for (int p = pattern.colptr[j]; p < pattern.colptr[j + 1]; ++p) {
      const int i = pattern.rowidx[p];
      ++rowptr[i + 1];
      if (i != j) ++rowptr[j + 1];
    }
  for (int i = 0; i < n; ++i) rowptr[i + 1] += rowptr[i];
  std::vector<int> col(rowptr.back()), source(rowptr.back());
  std::vector<int> next(rowptr.begin(), rowptr.end() - 1);
  for (int j = 0; j < n; ++j)  // column by column: row i receives its entries in ascending column order
    for (int p = pattern.colptr[j]; p < pattern.colptr[j + 1]; ++p) {
      const int i = pattern.rowidx[p];
      col[next[i]] = j;
      source[next[i]++] = p;
      if (i != j) {
        col[next[j]] = i;
        source[next[j]++] = p;
      }
    }
  // then whole blocks: the first row of a block row names its block columns, the others must match
  SymmetricCsr a;
  a.n = n;
  a.block = block;
  const int rows = n / block;
  a.rowptr.assign(rows + 1, 0);
  a.source.resize(col.size());
  for (int i = 0; i < rows; ++i) {
    const int first = block * i, width = rowptr[first + 1] - rowptr[first];
    requireWholeBlocks(width % block == 0);
    const int base = static_cast<int>(a.col.size());
    for (int e = rowptr[first]; e < rowptr[first + 1]; e += block) {
      requireWholeBlocks(col[e] % block == 0);
      a.col.push_back(col[e] / block);
    }
    a.rowptr[i + 1] = static_cast<int>(a.col.size());
    for (int r = 0; r < block; ++r) {
      const int row = first + r;
      requireWholeBlocks(rowptr[row + 1] - rowptr[row] == width);
      for (int k = 0; k < width; ++k) {
        const int e = rowptr[row] + k, b = base + k / block, c = k % block;
        requireWholeBlocks(col[e] == block * a.col[b] + c);
        a.source[(static_cast<std::size_t>(b) * block + c) * block + r] = source[e];
      }
    }
  }
  return a;
}

namespace {

// y = A x over block rows [lo, hi), columns c and c + 1 of x and y when two, else column c alone.
// Each row's sum runs in ascending column order; there are no fused multiply-adds, so a vector
// instruction set gives the same bits.
template <int B, int Cols>
[[gnu::always_inline]] inline void multiplyBlockRows(const SymmetricCsr& a, const double* v, const double* x,
                                                    double* y, int lo, int hi) {
  const std::size_t n = a.n;
  for (int i = lo; i < hi; ++i) {
    double s[Cols][B] = {};
    for (int e = a.rowptr[i]; e < a.rowptr[i + 1]; ++e) {
      const double* blockValues = v + static_cast<std::size_t>(e) * B * B;
      const double* xj = x + static_cast<std::size_t>(B) * a.col[e];
      for (int c = 0; c < B; ++c) {
        double xc[Cols];
        for (int k = 0; k < Cols; ++k) xc[k] = xj[k * n + c];
        for (int r = 0; r < B; ++r)
          for (int k = 0; k < Cols; ++k) s[k][r] += blockValues[c * B + r] * xc[k];
      }
    }
    for (int k = 0; k < Cols; ++k)
      for (int r = 0; r < B; ++r) y[k * n + static_cast<std::size_t>(B) * i + r] = s[k][r];
  }
}

// y = A x over block rows [lo, hi), every column.
template <int B>
[[gnu::always_inline]] inline void multiplyRowsBody(const SymmetricCsr& a, const double* v, const double* x,
                                                   double* y, int ncols, int lo, int hi) {
  const std::size_t n = a.n;
  int c = 0;
  for (; c + 1 < ncols; c += 2)  // two columns per pass over the values
    multiplyBlockRows<B, 2>(a, v, x + c * n, y + c * n, lo, hi);
  for (; c < ncols; ++c) multiplyBlockRows<B, 1>(a, v, x + c * n, y + c * n, lo, hi);
}

template <int B>
void multiplyRows(const SymmetricCsr& a, const double* v, const double* x, double* y, int ncols, int lo, int hi) {
  multiplyRowsBody<B>(a, v, x, y, ncols, lo, hi);
}

using RowProduct = void (*)(const SymmetricCsr&, const double*, const double*, double*, int, int, int);

#if defined(__GNUC__) && defined(__x86_64__)
// The same product compiled for AVX2 (without FMA), taken where the processor has it: 4 doubles per
// instruction instead of SSE2's 2.
template <int B>
__attribute__((target("avx2"))) void multiplyRowsAvx2(const SymmetricCsr& a, const double* v, const double* x,
                                                      double* y, int ncols, int lo, int hi) {
  multiplyRowsBody<B>(a, v, x, y, ncols, lo, hi);
}
#endif

RowProduct rowProduct(int block) {
#if defined(__GNUC__) && defined(__x86_64__)
  if (hasAvx2()) switch (block) {
      case 1: return multiplyRowsAvx2<1>;
      case 3: return multiplyRowsAvx2<3>;
      case 6: return multiplyRowsAvx2<6>;
      default: break;
    }
#endif
  switch (block) {
    case 1: return multiplyRows<1>;
    case 3: return multiplyRows<3>;
    case 6: return multiplyRows<6>;
    default: throw std::logic_error("symmetric CSR: block size must be 1, 3 or 6");
  }
}

// Per-column sums of one reduction (at most kMaxColumns columns; two sums per column at most).
constexpr int kMaxColumns = 4;
struct Sums {
  double v[2 * kMaxColumns] = {};
};
Sums add(const Sums& a, const Sums& b) {
  Sums s;
  for (int c = 0; c < 2 * kMaxColumns; ++c) s.v[c] = a.v[c] + b.v[c];
  return s;
}

}  // namespace

void symmetricMultiply(const SymmetricCsr& a, const std::vector<double>& full, const double* x, double* y,
                       int ncols) {
  const RowProduct product = rowProduct(a.block);
  parallelFor(0, a.n / a.block, std::max(1, kGrain / a.block),
              [&](const IndexRange& r) { product(a, full.data(), x, y, ncols, r.begin(), r.end()); });
}

// Each iteration is three parallel passes over both columns together: q = A p with p.q; the update of x and
// r with r.r, and for a block-local preconditioner z = M^-1 r with r.z (otherwise two more passes); the new
// direction. Every sum runs over fixed chunks of whole block rows, joined in chunk order.
PcgResult preconditionedCg(const SymmetricCsr& a, const std::vector<double>& upperValues,
                           LinearSolver& preconditioner, const double* b, double* x, int ncols, double tolerance,
                           int maxIterations, PcgScratch& s, bool startFromX) {
  if (ncols < 1 || ncols > kMaxColumns) throw std::logic_error("conjugate gradients: 1 to 4 columns");
  const int n = a.n, block = a.block, rows = n / block;
  const int chunkRows = std::max(1, kChunk / block), chunk = chunkRows * block;
  const RowProduct product = rowProduct(block);
  const bool local = preconditioner.localBlock() > 0 && block % preconditioner.localBlock() == 0;
  const std::size_t total = static_cast<std::size_t>(n) * ncols;
  s.full.resize(a.nnz());
  parallelFor(0, a.nnz(), 4 * kChunk, [&](const IndexRange& r) {
    for (int e = r.begin(); e != r.end(); ++e) s.full[e] = upperValues[a.source[e]];
  });
  s.r.resize(total);
  s.z.resize(total);
  s.p.resize(total);
  s.q.resize(total);
  double *r = s.r.data(), *z = s.z.data(), *p = s.p.data(), *q = s.q.data();
  auto at = [n](int c, int i) { return static_cast<std::size_t>(c) * n + i; };
  auto columnDots = [&](const double* u, const double* w) {  // u.w per column
    return orderedReduce(n, chunk, Sums{}, [&](int lo, int hi) {
      Sums d;
      for (int c = 0; c < ncols; ++c) d.v[c] = dotRange(u + at(c, 0), w + at(c, 0), lo, hi);
      return d;
    }, add);
  };
  double bound[kMaxColumns] = {}, rz[kMaxColumns] = {}, alpha[kMaxColumns] = {}, beta[kMaxColumns] = {};
  bool done[kMaxColumns] = {};
  PcgResult result;
  const Sums bb = columnDots(b, b);
  for (int c = 0; c < ncols; ++c) bound[c] = tolerance * std::sqrt(bb.v[c]);
  if (!startFromX) preconditioner.solve(b, x, ncols);  // x0 = M^-1 b
  auto residuals = [&] {              // r = b - A x; true when every column meets its bound
    const Sums rr = orderedReduce(rows, chunkRows, Sums{}, [&](int lo, int hi) {
      product(a, s.full.data(), x, r, ncols, lo, hi);
      Sums d;
      for (int c = 0; c < ncols; ++c)
        for (int i = lo * block; i < hi * block; ++i) {
          r[at(c, i)] = b[at(c, i)] - r[at(c, i)];
          d.v[c] += r[at(c, i)] * r[at(c, i)];
        }
      return d;
    }, add);
    bool all = true;
    result.worstResidual = 0;
    for (int c = 0; c < ncols; ++c) {
      const double norm = std::sqrt(rr.v[c]);
      done[c] = norm <= bound[c];
      all = all && done[c];
      if (bound[c] > 0) result.worstResidual = std::max(result.worstResidual, norm * tolerance / bound[c]);
    }
    return all;
  };
  if (residuals()) {
    result.converged = true;
    return result;
  }
  preconditioner.solve(r, z, ncols);
  s.p = s.z;
  p = s.p.data();
  const Sums rz0 = columnDots(r, z);
  for (int c = 0; c < ncols; ++c) rz[c] = rz0.v[c];
  for (int it = 1; it <= maxIterations; ++it) {
    result.iterations = it;
    const Sums pq = orderedReduce(rows, chunkRows, Sums{}, [&](int lo, int hi) {  // q = A p, and p.q
      product(a, s.full.data(), p, q, ncols, lo, hi);
      Sums d;
      for (int c = 0; c < ncols; ++c) d.v[c] = dotRange(p + at(c, 0), q + at(c, 0), lo * block, hi * block);
      return d;
    }, add);
    for (int c = 0; c < ncols; ++c) {
      if (done[c]) continue;
      if (!(pq.v[c] > 0)) return result;  // not positive definite along p: give up, the caller refactorises
      alpha[c] = rz[c] / pq.v[c];
    }
    // x and r, with r.r; a block-local preconditioner (block Jacobi) also gives z = M^-1 r and r.z here
    const Sums rr = orderedReduce(n, chunk, Sums{}, [&](int lo, int hi) {
      Sums d;
      for (int c = 0; c < ncols; ++c) {
        if (done[c]) continue;
        for (int i = lo; i < hi; ++i) {
          x[at(c, i)] += alpha[c] * p[at(c, i)];
          r[at(c, i)] -= alpha[c] * q[at(c, i)];
          d.v[c] += r[at(c, i)] * r[at(c, i)];
        }
        if (!local) continue;
        preconditioner.solveRows(r + at(c, 0), z + at(c, 0), lo, hi);
        d.v[kMaxColumns + c] = dotRange(r + at(c, 0), z + at(c, 0), lo, hi);
      }
      return d;
    }, add);
    bool all = true;
    for (int c = 0; c < ncols; ++c) {
      if (!done[c]) done[c] = std::sqrt(rr.v[c]) <= bound[c];
      all = all && done[c];
    }
    bool fresh = local;  // z and r.z belong to the r now held
    if (all) {
      if (residuals()) {  // confirmed with the true residual, not the recurrence
        result.converged = true;
        return result;
      }
      fresh = false;  // r is now the true residual
    }
    if (it == maxIterations) break;
    Sums next;
    if (fresh) {
      for (int c = 0; c < ncols; ++c) next.v[c] = rr.v[kMaxColumns + c];
    } else {
      preconditioner.solve(r, z, ncols);
      next = columnDots(r, z);
    }
    for (int c = 0; c < ncols; ++c) {
      if (done[c]) continue;
      beta[c] = next.v[c] / rz[c];
      rz[c] = next.v[c];
    }
    parallelFor(0, n, 4 * kChunk, [&](const IndexRange& rg) {
      for (int c = 0; c < ncols; ++c) {
        if (done[c]) continue;
        for (int i = rg.begin(); i != rg.end(); ++i) p[at(c, i)] = z[at(c, i)] + beta[c] * p[at(c, i)];
      }
    });
  }
  residuals();
  return result;
}

}  // namespace thicket
