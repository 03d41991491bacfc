#include "engine/pcg.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/parallel.h"

namespace thicket {
namespace {

constexpr int kChunk = 512;  // fixed reduction chunks (engine/parallel.h: orderedSum); 3D runs from 86 particles have two
constexpr int kGrain = 256;   // rows per task of the product

double dot(const double* a, const double* b, int n) {
  return orderedSum(n, kChunk, [&](int lo, int hi) {
    double s = 0;
    for (int i = lo; i < hi; ++i) s += a[i] * b[i];
    return s;
  });
}

}  // namespace

SymmetricCsr SymmetricCsr::fromUpper(const SparsePattern& pattern, int block) {
  if (block < 1 || pattern.n % block != 0)
    throw std::logic_error("symmetric CSR: the pattern is not made of whole blocks");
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
    if (width % block != 0) throw std::logic_error("symmetric CSR: the pattern is not made of whole blocks");
    const int base = static_cast<int>(a.col.size());
    for (int e = rowptr[first]; e < rowptr[first + 1]; e += block) {
      if (col[e] % block != 0) throw std::logic_error("symmetric CSR: the pattern is not made of whole blocks");
      a.col.push_back(col[e] / block);
    }
    a.rowptr[i + 1] = static_cast<int>(a.col.size());
    for (int r = 0; r < block; ++r) {
      const int row = first + r;
      if (rowptr[row + 1] - rowptr[row] != width)
        throw std::logic_error("symmetric CSR: the pattern is not made of whole blocks");
      for (int k = 0; k < width; ++k) {
        const int e = rowptr[row] + k, b = base + k / block, c = k % block;
        if (col[e] != block * a.col[b] + c)
          throw std::logic_error("symmetric CSR: the pattern is not made of whole blocks");
        a.source[(static_cast<std::size_t>(b) * block + c) * block + r] = source[e];
      }
    }
  }
  return a;
}

namespace {

// y = A x over block rows [lo, hi), columns c and c + 1 of x and y when two, else column c alone.
template <int B, int Cols>
void multiplyBlockRows(const SymmetricCsr& a, const double* v, const double* x, double* y, int lo, int hi) {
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

template <int B>
void multiplyBlocks(const SymmetricCsr& a, const double* v, const double* x, double* y, int ncols) {
  const std::size_t n = a.n;
  const int rows = a.n / B;
  parallelFor(0, rows, std::max(1, kGrain / B), [&](const IndexRange& r) {
    int c = 0;
    for (; c + 1 < ncols; c += 2)  // two columns per pass over the values
      multiplyBlockRows<B, 2>(a, v, x + c * n, y + c * n, r.begin(), r.end());
    for (; c < ncols; ++c) multiplyBlockRows<B, 1>(a, v, x + c * n, y + c * n, r.begin(), r.end());
  });
}

}  // namespace

void symmetricMultiply(const SymmetricCsr& a, const std::vector<double>& full, const double* x, double* y,
                       int ncols) {
  switch (a.block) {
    case 1: return multiplyBlocks<1>(a, full.data(), x, y, ncols);
    case 3: return multiplyBlocks<3>(a, full.data(), x, y, ncols);
    case 6: return multiplyBlocks<6>(a, full.data(), x, y, ncols);
    default: throw std::logic_error("symmetric CSR: block size must be 1, 3 or 6");
  }
}

PcgResult preconditionedCg(const SymmetricCsr& a, const std::vector<double>& upperValues,
                           LinearSolver& preconditioner, const double* b, double* x, int ncols, double tolerance,
                           int maxIterations, PcgScratch& s) {
  const int n = a.n;
  const std::size_t total = static_cast<std::size_t>(n) * ncols;
  s.full.resize(a.nnz());
  parallelFor(0, a.nnz(), 4 * kChunk, [&](const IndexRange& r) {
    for (int e = r.begin(); e != r.end(); ++e) s.full[e] = upperValues[a.source[e]];
  });
  s.r.resize(total);
  s.z.resize(total);
  s.p.resize(total);
  s.q.resize(total);
  std::vector<double> bound(ncols), rz(ncols);
  std::vector<char> done(ncols, 0);
  PcgResult result;
  preconditioner.solve(b, x, ncols);  // x0 = M^-1 b
  auto residuals = [&] {              // r = b - A x; true when every column meets its bound
    bool all = true;
    result.worstResidual = 0;
    symmetricMultiply(a, s.full, x, s.r.data(), ncols);
    parallelFor(0, static_cast<int>(total), 4 * kChunk, [&](const IndexRange& rg) {
      for (int i = rg.begin(); i != rg.end(); ++i) s.r[i] = b[i] - s.r[i];
    });
    for (int c = 0; c < ncols; ++c) {
      const double* r = s.r.data() + static_cast<std::size_t>(c) * n;
      const double norm = std::sqrt(dot(r, r, n));
      done[c] = norm <= bound[c];
      all = all && done[c];
      if (bound[c] > 0) result.worstResidual = std::max(result.worstResidual, norm * tolerance / bound[c]);
    }
    return all;
  };
  for (int c = 0; c < ncols; ++c) {
    const double* bc = b + static_cast<std::size_t>(c) * n;
    bound[c] = tolerance * std::sqrt(dot(bc, bc, n));
  }
  if (residuals()) {
    result.converged = true;
    return result;
  }
  preconditioner.solve(s.r.data(), s.z.data(), ncols);
  s.p = s.z;
  for (int c = 0; c < ncols; ++c) {
    const std::size_t o = static_cast<std::size_t>(c) * n;
    rz[c] = dot(s.r.data() + o, s.z.data() + o, n);
  }
  for (int it = 1; it <= maxIterations; ++it) {
    result.iterations = it;
    symmetricMultiply(a, s.full, s.p.data(), s.q.data(), ncols);  // columns already done are not used
    bool all = true;
    for (int c = 0; c < ncols; ++c) {
      if (done[c]) continue;
      const std::size_t o = static_cast<std::size_t>(c) * n;
      double *xc = x + o, *r = s.r.data() + o, *p = s.p.data() + o, *q = s.q.data() + o;
      const double pq = dot(p, q, n);
      if (!(pq > 0)) return result;  // not positive definite along p: give up, the caller refactorises
      const double alpha = rz[c] / pq;
      const double rr = orderedSum(n, kChunk, [&](int lo, int hi) {
        double sum = 0;
        for (int i = lo; i < hi; ++i) {
          xc[i] += alpha * p[i];
          r[i] -= alpha * q[i];
          sum += r[i] * r[i];
        }
        return sum;
      });
      done[c] = std::sqrt(rr) <= bound[c];
      all = all && done[c];
    }
    if (all && residuals()) {  // confirmed with the true residual, not the recurrence
      result.converged = true;
      return result;
    }
    if (it == maxIterations) break;
    preconditioner.solve(s.r.data(), s.z.data(), ncols);
    for (int c = 0; c < ncols; ++c) {
      if (done[c]) continue;
      const std::size_t o = static_cast<std::size_t>(c) * n;
      const double* z = s.z.data() + o;
      double* p = s.p.data() + o;
      const double next = dot(s.r.data() + o, z, n);
      const double beta = next / rz[c];
      rz[c] = next;
      parallelFor(0, n, 4 * kChunk, [&](const IndexRange& rg) {
        for (int i = rg.begin(); i != rg.end(); ++i) p[i] = z[i] + beta * p[i];
      });
    }
  }
  residuals();
  return result;
}

}  // namespace thicket
