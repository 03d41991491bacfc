// The collapse fit (docs/analysis.md §4): loss terms against hand-computed values, and recovery of known alpha,
// beta from synthetic data generated with a known master curve and noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "engine/analysis/collapse_fit.h"

namespace thicket {
namespace {

// Four points; with alpha = 0.25, beta = 0.3: chi = 0.5, 0.6, 1.1, 1.0.
const std::vector<FitPoint> kHand = {{2, 0, 0.0}, {0, 2, 1.0}, {2, 2, 2.0}, {4, 0, 0.5}};

TEST(CollapseFit, CollapseLossByHand) {
  // sorted by chi: logEta 0, 1, 0.5, 2 -> jumps 1, 0.5, 1.5 -> mean 1
  EXPECT_DOUBLE_EQ(collapseLoss(kHand, 0.25, 0.3), 1.0);
  // alpha = beta = 0.25: chi = 0.5, 0.5, 1.0, 1.0; ties sorted by logEta: 0, 1, 0.5, 2 -> the same jumps
  EXPECT_DOUBLE_EQ(collapseLoss(kHand, 0.25, 0.25), 1.0);
  // beta = 0.1: chi = 0.5, 0.2, 0.7, 1.0 -> logEta 1, 0, 2, 0.5 -> jumps 1, 2, 1.5 -> 1.5
  EXPECT_DOUBLE_EQ(collapseLoss(kHand, 0.25, 0.1), 1.5);
}

TEST(CollapseFit, DivergeLossByHand) {
  // median log eta = 0.75; the tail is (1.0, chi 0.6) and (2.0, chi 1.1): chi = 0.5 log eta + 0.1,
  // at log eta_max = 3: 1.6, so L_diverge = 0.6
  EXPECT_DOUBLE_EQ(logEtaQuantile(kHand, 0.5), 0.75);
  int tail = 0;
  EXPECT_NEAR(divergeLoss(kHand, 0.25, 0.3, 0.75, 3.0, &tail), 0.6, 1e-12);
  EXPECT_EQ(tail, 2);
  const LossTerms t = fitLoss(kHand, 0.25, 0.3, 0.75, 3.0);
  EXPECT_NEAR(t.total, 1.6, 1e-12);
  // a tail of one point has no line: the term is 0 and says so through tailPoints
  EXPECT_EQ(divergeLoss(kHand, 0.25, 0.3, 1.5, 3.0, &tail), 0.0);
  EXPECT_EQ(tail, 1);
}

TEST(CollapseFit, TailThresholdKeepsAtLeastMinPoints) {
  // log eta sorted: 0, 0.5, 1, 2
  EXPECT_DOUBLE_EQ(tailThreshold(kHand, 0.5, 2), 0.75);  // the median leaves two above it
  EXPECT_DOUBLE_EQ(tailThreshold(kHand, 0.5, 3), 0.25);  // lowered to halfway between the third and fourth
  EXPECT_DOUBLE_EQ(tailThreshold(kHand, 0.9, 2), 0.75);  // the 0.9-quantile (1.7) leaves one: lowered
  EXPECT_DOUBLE_EQ(tailThreshold(kHand, 0.9, 4), -1.0);  // all four: below the smallest
  EXPECT_DOUBLE_EQ(tailThreshold(kHand, 0.9, 9), -1.0);
  int tail = 0;
  divergeLoss(kHand, 0.25, 0.3, tailThreshold(kHand, 0.9, 3), 3.0, &tail);
  EXPECT_EQ(tail, 3);
}

TEST(CollapseFit, WeightedMomentsOfABowl) {
  Landscape l;
  for (int k = 0; k < 81; ++k) {
    l.alpha.push_back(0.2 + 0.001 * k);
    l.beta.push_back(0.28 + 0.001 * k);
  }
  for (double a : l.alpha)
    for (double b : l.beta) l.loss.push_back(100 * ((a - 0.23) * (a - 0.23) + 2 * (b - 0.31) * (b - 0.31)));
  const BestFit f = weightedMoments(l, 0.05);
  EXPECT_NEAR(f.alpha0, 0.23, 1e-4);
  EXPECT_NEAR(f.beta0, 0.31, 1e-4);
  EXPECT_NEAR(f.alphaAtMin, 0.23, 1e-9);
  EXPECT_GT(f.alphaErr, f.betaErr);  // the bowl is twice as steep in beta
  EXPECT_NEAR(f.covariance, 0.0, 1e-8);
}

std::uint64_t next(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniform(std::uint64_t& s, double lo, double hi) { return lo + (hi - lo) * (next(s) >> 11) * 0x1.0p-53; }

// A master curve linear near the divergence, log10 eta = log10 eta_max - 5 (1 - chi), so that the tail
// line meets chi = 1 at eta_max exactly at the true parameters; noise 0.01 in log10 eta.
std::vector<FitPoint> synthetic(double alpha, double beta, std::uint64_t seed, double logEtaMax) {
  std::vector<FitPoint> p;
  std::uint64_t s = seed;
  while (p.size() < 80) {
    const double znl = uniform(s, 0.3, 3.2), zl = uniform(s, 0.0, 2.6);
    const double chi = alpha * znl + beta * zl;
    if (chi > 0.97 || chi < 0.2) continue;
    p.push_back({znl, zl, logEtaMax - 5 * (1 - chi) + uniform(s, -0.01, 0.01)});
  }
  return p;
}

TEST(CollapseFit, RecoversKnownAlphaBeta) {
  const double logEtaMax = std::log10(3e4);
  const double alpha = 0.25, betas[] = {0.262, 0.30, 0.32};
  std::vector<std::vector<FitPoint>> all;
  std::vector<BestFit> first;
  for (int m = 0; m < 3; ++m) {
    const std::vector<FitPoint> p = synthetic(alpha, betas[m], 17 + m, logEtaMax);
    const double tail = logEtaQuantile(p, 0.5);
    // the 2D default ranges of thicket fit: alpha 1/4 +- 0.05, beta from 1/4 - 0.03 to 1/3 + 0.03
    const Landscape l = lossLandscape(p, 0.20, 0.30, 0.22, 1.0 / 3 + 0.03, 101, tail, logEtaMax);
    const BestFit f = weightedMoments(l, 0.05);
    EXPECT_NEAR(f.alpha0, alpha, 0.005) << "mu " << m;
    EXPECT_NEAR(f.beta0, betas[m], 0.005) << "mu " << m;
    EXPECT_GT(f.alphaErr, 0.0);
    EXPECT_LT(f.alphaErr, 0.02);
    all.push_back(p);
    first.push_back(f);
  }
  const JointFit j = secondLayer(all, first, 4, 1);
  double start = 0;
  {
    std::vector<double> a, b;
    for (const BestFit& f : first) a.push_back(f.alpha0), b.push_back(f.beta0);
    start = pooledSmoothness(all, a, b);
  }
  EXPECT_LE(j.loss, start + 1e-12);  // never worse than its starting point (zero penalty there)
  for (int m = 0; m < 3; ++m) {
    EXPECT_NEAR(j.alpha[m], alpha, 0.005) << "mu " << m;
    EXPECT_NEAR(j.beta[m], betas[m], 0.005) << "mu " << m;
  }
}

// The paper's curve, eta_r = 100 ((1 - 0.72) / (1 - chi))^2, sampled only up to eta_r ~ 3000 as a 2D study at
// N = 500 is: a straight line through the upper half of log10 eta_r(chi) is steeper than the curve near its
// top, so the median tail pulls alpha, beta below the truth; a tail of the top tenth is nearer the curve's
// local slope (docs/physics-choices.md, the fit's tail).
TEST(CollapseFit, ANarrowTailIsLessBiasedOnACurvedMasterCurve) {
  const double logEtaMax = std::log10(3e4), alpha = 0.25, beta = 0.30;
  std::vector<FitPoint> p;
  std::uint64_t s = 5;
  while (p.size() < 40) {
    const double znl = uniform(s, 0.3, 3.2), zl = uniform(s, 0.0, 2.6);
    const double chi = alpha * znl + beta * zl;
    if (chi > 0.95 || chi < 0.4) continue;
    p.push_back({znl, zl, 2 + 2 * std::log10(0.28 / (1 - chi))});
  }
  const auto offBy = [&](double tail) {
    const BestFit f = weightedMoments(lossLandscape(p, 0.20, 0.30, 0.22, 1.0 / 3 + 0.03, 101, tail, logEtaMax), 0.05);
    return std::hypot(f.alpha0 - alpha, f.beta0 - beta);
  };
  const double median = offBy(tailThreshold(p, 0.5, 3)), top = offBy(tailThreshold(p, 0.9, 3));
  EXPECT_GT(median, 0.01);
  EXPECT_LT(top, 0.6 * median);
}

}  // namespace
}  // namespace thicket
