#include "engine/analysis/collapse_fit.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

namespace thicket {
namespace {

double chiOf(const FitPoint& x, double a, double b) { return a * x.zNL + b * x.zL; }

// Mean |delta log eta| over (chi, logEta) pairs sorted by chi (ties by logEta, so the order is fixed).
double meanJump(std::vector<std::pair<double, double>>& v) {
  if (v.size() < 2) return 0;
  std::sort(v.begin(), v.end());
  double s = 0;
  for (size_t k = 1; k < v.size(); ++k) s += std::abs(v[k].second - v[k - 1].second);
  return s / static_cast<double>(v.size() - 1);
}

std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double uniform(std::uint64_t& s) { return static_cast<double>(splitmix(s) >> 11) * 0x1.0p-53; }

// Nelder-Mead on f from x0 with initial step h; standard coefficients (1, 2, 0.5, 0.5).
template <class F>
std::vector<double> nelderMead(F f, std::vector<double> x0, double h, int maxEvaluations, int* evaluations) {
  const size_t n = x0.size();
  std::vector<std::vector<double>> s(n + 1, x0);
  std::vector<double> fs(n + 1);
  for (size_t k = 0; k < n; ++k) s[k + 1][k] += h;
  for (size_t k = 0; k <= n; ++k) fs[k] = f(s[k]);
  int evals = static_cast<int>(n + 1);
  std::vector<size_t> order(n + 1);
  while (evals < maxEvaluations) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return fs[a] < fs[b]; });
    const size_t best = order[0], worst = order[n], second = order[n - 1];
    double size = 0;
    for (size_t k = 0; k <= n; ++k)
      for (size_t d = 0; d < n; ++d) size = std::max(size, std::abs(s[k][d] - s[best][d]));
    if (size < 1e-7) break;
    std::vector<double> c(n, 0.0);
    for (size_t k = 0; k <= n; ++k)
      if (k != worst)
        for (size_t d = 0; d < n; ++d) c[d] += s[k][d] / n;
    auto along = [&](double t) {
      std::vector<double> x(n);
      for (size_t d = 0; d < n; ++d) x[d] = c[d] + t * (s[worst][d] - c[d]);
      return x;
    };
    const std::vector<double> xr = along(-1.0);
    const double fr = f(xr);
    ++evals;
    if (fr < fs[best]) {
      const std::vector<double> xe = along(-2.0);
      const double fe = f(xe);
      ++evals;
      if (fe < fr) { s[worst] = xe; fs[worst] = fe; }
      else { s[worst] = xr; fs[worst] = fr; }
    } else if (fr < fs[second]) {
      s[worst] = xr;
      fs[worst] = fr;
    } else {
      const std::vector<double> xc = fr < fs[worst] ? along(-0.5) : along(0.5);
      const double fc = f(xc);
      ++evals;
      if (fc < std::min(fr, fs[worst])) {
        s[worst] = xc;
        fs[worst] = fc;
      } else {  // shrink toward the best
        for (size_t k = 0; k <= n; ++k) {
          if (k == best) continue;
          for (size_t d = 0; d < n; ++d) s[k][d] = s[best][d] + 0.5 * (s[k][d] - s[best][d]);
          fs[k] = f(s[k]);
          ++evals;
        }
      }
    }
  }
  *evaluations += evals;
  const size_t best = static_cast<size_t>(std::min_element(fs.begin(), fs.end()) - fs.begin());
  return s[best];
}

}  // namespace

double collapseLoss(const std::vector<FitPoint>& p, double a, double b) {
  std::vector<std::pair<double, double>> v;
  v.reserve(p.size());
  for (const FitPoint& x : p) v.emplace_back(chiOf(x, a, b), x.logEta);
  return meanJump(v);
}

double divergeLoss(const std::vector<FitPoint>& p, double a, double b, double tailThreshold, double logEtaMax,
                   int* tailPoints) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const FitPoint& x : p) {
    if (x.logEta <= tailThreshold) continue;
    const double y = chiOf(x, a, b);
    n += 1;
    sx += x.logEta;
    sy += y;
    sxx += x.logEta * x.logEta;
    sxy += x.logEta * y;
  }
  if (tailPoints) *tailPoints = static_cast<int>(n);
  const double det = n * sxx - sx * sx;
  if (n < 2 || det <= 1e-14 * std::max(1.0, n * sxx)) return 0;
  const double slope = (n * sxy - sx * sy) / det, intercept = (sy - slope * sx) / n;
  return std::abs(slope * logEtaMax + intercept - 1.0);
}

LossTerms fitLoss(const std::vector<FitPoint>& p, double a, double b, double tailThreshold, double logEtaMax) {
  LossTerms t;
  t.collapse = collapseLoss(p, a, b);
  t.diverge = divergeLoss(p, a, b, tailThreshold, logEtaMax, &t.tailPoints);
  t.total = t.collapse + t.diverge;
  return t;
}

double logEtaQuantile(const std::vector<FitPoint>& p, double q) {
  if (p.empty()) return 0;
  std::vector<double> v;
  for (const FitPoint& x : p) v.push_back(x.logEta);
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double tailThreshold(const std::vector<FitPoint>& p, double q, int minPoints) {
  const double t = logEtaQuantile(p, q);
  std::vector<double> v;
  for (const FitPoint& x : p) v.push_back(x.logEta);
  std::sort(v.begin(), v.end(), std::greater<>());
  const size_t above = static_cast<size_t>(std::count_if(v.begin(), v.end(), [t](double x) { return x > t; }));
  const size_t want = static_cast<size_t>(std::max(minPoints, 0));
  if (above >= want || v.empty()) return t;
  if (want >= v.size()) return v.back() - 1;
  return 0.5 * (v[want - 1] + v[want]);
}

Landscape lossLandscape(const std::vector<FitPoint>& p, double aLo, double aHi, double bLo, double bHi, int n,
                        double tailThreshold, double logEtaMax) {
  Landscape l;
  for (int k = 0; k < n; ++k) {
    const double t = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
    l.alpha.push_back(aLo + t * (aHi - aLo));
    l.beta.push_back(bLo + t * (bHi - bLo));
  }
  l.loss.resize(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) l.loss[static_cast<size_t>(i) * n + j] = fitLoss(p, l.alpha[i], l.beta[j], tailThreshold, logEtaMax).total;
  return l;
}

BestFit weightedMoments(const Landscape& l, double bestFraction) {
  BestFit f;
  const size_t nb = l.beta.size();
  std::vector<double> sorted = l.loss;
  std::sort(sorted.begin(), sorted.end());
  const size_t k = std::clamp<size_t>(static_cast<size_t>(std::ceil(bestFraction * sorted.size())), 2, sorted.size());
  f.lossMin = sorted.front();
  f.temperature = sorted[k - 1] - sorted.front();
  if (!(f.temperature > 0)) f.temperature = 1e-12 * std::max(1.0, std::abs(f.lossMin));
  const size_t at = static_cast<size_t>(std::min_element(l.loss.begin(), l.loss.end()) - l.loss.begin());
  f.alphaAtMin = l.alpha[at / nb];
  f.betaAtMin = l.beta[at % nb];
  double w = 0, ma = 0, mb = 0;
  for (size_t q = 0; q < l.loss.size(); ++q) {
    const double wq = std::exp(-(l.loss[q] - f.lossMin) / f.temperature);
    w += wq;
    ma += wq * l.alpha[q / nb];
    mb += wq * l.beta[q % nb];
  }
  f.alpha0 = ma / w;
  f.beta0 = mb / w;
  double vaa = 0, vbb = 0, vab = 0;
  for (size_t q = 0; q < l.loss.size(); ++q) {
    const double wq = std::exp(-(l.loss[q] - f.lossMin) / f.temperature) / w;
    const double da = l.alpha[q / nb] - f.alpha0, db = l.beta[q % nb] - f.beta0;
    vaa += wq * da * da;
    vbb += wq * db * db;
    vab += wq * da * db;
  }
  f.alphaErr = std::sqrt(vaa);
  f.betaErr = std::sqrt(vbb);
  f.covariance = vab;
  return f;
}

double pooledSmoothness(const std::vector<std::vector<FitPoint>>& perMu, const std::vector<double>& a,
                        const std::vector<double>& b) {
  std::vector<std::pair<double, double>> v;
  for (size_t m = 0; m < perMu.size(); ++m)
    for (const FitPoint& x : perMu[m]) v.emplace_back(chiOf(x, a[m], b[m]), x.logEta);
  return meanJump(v);
}

JointFit secondLayer(const std::vector<std::vector<FitPoint>>& perMu, const std::vector<BestFit>& first, int restarts,
                     std::uint64_t seed) {
  const size_t m = perMu.size();
  auto objective = [&](const std::vector<double>& x) {
    std::vector<double> a(x.begin(), x.begin() + m), b(x.begin() + m, x.end());
    double penalty = 0;
    for (size_t i = 0; i < m; ++i)
      penalty += (a[i] - first[i].alpha0) * (a[i] - first[i].alpha0) + (b[i] - first[i].beta0) * (b[i] - first[i].beta0);
    return penalty + pooledSmoothness(perMu, a, b);
  };
  std::vector<double> x0(2 * m);
  for (size_t i = 0; i < m; ++i) {
    x0[i] = first[i].alpha0;
    x0[m + i] = first[i].beta0;
  }
  JointFit out;
  std::vector<double> best = nelderMead(objective, x0, 0.01, 4000, &out.evaluations);
  double fBest = objective(best);
  std::uint64_t state = seed;
  for (int r = 0; r < restarts; ++r) {
    std::vector<double> start = best;
    for (double& v : start) v += 0.02 * (uniform(state) - 0.5);
    const std::vector<double> x = nelderMead(objective, start, 0.005, 4000, &out.evaluations);
    const double fx = objective(x);
    if (fx < fBest) {
      fBest = fx;
      best = x;
    }
  }
  out.alpha.assign(best.begin(), best.begin() + m);
  out.beta.assign(best.begin() + m, best.end());
  out.loss = fBest;
  out.smoothness = pooledSmoothness(perMu, out.alpha, out.beta);
  return out;
}

}  // namespace thicket
