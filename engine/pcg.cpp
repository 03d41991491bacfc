#include "engine/pcg.h"

#include <algorithm>
#include <cmath>

namespace thicket {
namespace {

double dot(const double* a, const double* b, int n) {
  double s = 0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

void symmetricUpperMultiply(const SparsePattern& pattern, const std::vector<double>& values, const double* x,
                            double* y) {
  const int n = pattern.n;
  std::fill(y, y + n, 0.0);
  for (int j = 0; j < n; ++j) {
    double yj = 0;
    const double xj = x[j];
    for (int p = pattern.colptr[j]; p < pattern.colptr[j + 1]; ++p) {
      const int i = pattern.rowidx[p];
      const double v = values[p];
      yj += v * x[i];
      if (i != j) y[i] += v * xj;
    }
    y[j] += yj;
  }
}

PcgResult preconditionedCg(const SparsePattern& pattern, const std::vector<double>& values,
                           LinearSolver& preconditioner, const double* b, double* x, int ncols, double tolerance,
                           int maxIterations, PcgScratch& s) {
  const int n = pattern.n;
  const std::size_t total = static_cast<std::size_t>(n) * ncols;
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
    for (int c = 0; c < ncols; ++c) {
      double* r = s.r.data() + static_cast<std::size_t>(c) * n;
      const double* bc = b + static_cast<std::size_t>(c) * n;
      symmetricUpperMultiply(pattern, values, x + static_cast<std::size_t>(c) * n, r);
      for (int i = 0; i < n; ++i) r[i] = bc[i] - r[i];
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
  for (int c = 0; c < ncols; ++c) rz[c] = dot(s.r.data() + c * static_cast<std::size_t>(n), s.z.data() + c * static_cast<std::size_t>(n), n);
  for (int it = 1; it <= maxIterations; ++it) {
    result.iterations = it;
    bool all = true;
    for (int c = 0; c < ncols; ++c) {
      if (done[c]) continue;
      const std::size_t o = static_cast<std::size_t>(c) * n;
      double *xc = x + o, *r = s.r.data() + o, *p = s.p.data() + o, *q = s.q.data() + o;
      symmetricUpperMultiply(pattern, values, p, q);
      const double pq = dot(p, q, n);
      if (!(pq > 0)) return result;  // not positive definite along p: give up, the caller refactorises
      const double alpha = rz[c] / pq;
      for (int i = 0; i < n; ++i) {
        xc[i] += alpha * p[i];
        r[i] -= alpha * q[i];
      }
      done[c] = std::sqrt(dot(r, r, n)) <= bound[c];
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
      for (int i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
  }
  residuals();
  return result;
}

}  // namespace thicket
