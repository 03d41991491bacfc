#include "engine/pcg.h"

#include <algorithm>
#include <cmath>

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

SymmetricCsr SymmetricCsr::fromUpper(const SparsePattern& pattern) {
  SymmetricCsr a;
  a.n = pattern.n;
  a.rowptr.assign(a.n + 1, 0);
  for (int j = 0; j < a.n; ++j)
    for (int p = pattern.colptr[j]; p < pattern.colptr[j + 1]; ++p) {
      const int i = pattern.rowidx[p];
      ++a.rowptr[i + 1];
      if (i != j) ++a.rowptr[j + 1];
    }
  for (int i = 0; i < a.n; ++i) a.rowptr[i + 1] += a.rowptr[i];
  a.col.resize(a.nnz());
  a.source.resize(a.nnz());
  std::vector<int> next(a.rowptr.begin(), a.rowptr.end() - 1);
  // column by column: row i receives its entries in ascending column order
  for (int j = 0; j < a.n; ++j)
    for (int p = pattern.colptr[j]; p < pattern.colptr[j + 1]; ++p) {
      const int i = pattern.rowidx[p];
      a.col[next[i]] = j;
      a.source[next[i]++] = p;
      if (i != j) {
        a.col[next[j]] = i;
        a.source[next[j]++] = p;
      }
    }
  return a;
}

void symmetricMultiply(const SymmetricCsr& a, const std::vector<double>& full, const double* x, double* y,
                       int ncols) {
  const std::size_t n = a.n;
  parallelFor(0, a.n, kGrain, [&](const IndexRange& r) {
    int c = 0;
    for (; c + 1 < ncols; c += 2) {  // two columns per pass over the values
      const double *x0 = x + c * n, *x1 = x0 + n;
      double *y0 = y + c * n, *y1 = y0 + n;
      for (int i = r.begin(); i != r.end(); ++i) {
        double s0 = 0, s1 = 0;
        for (int e = a.rowptr[i]; e < a.rowptr[i + 1]; ++e) {
          const double v = full[e];
          const int j = a.col[e];
          s0 += v * x0[j];
          s1 += v * x1[j];
        }
        y0[i] = s0;
        y1[i] = s1;
      }
    }
    for (; c < ncols; ++c) {
      const double* xc = x + c * n;
      double* yc = y + c * n;
      for (int i = r.begin(); i != r.end(); ++i) {
        double s = 0;
        for (int e = a.rowptr[i]; e < a.rowptr[i + 1]; ++e) s += full[e] * xc[a.col[e]];
        yc[i] = s;
      }
    }
  });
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
