// The collapse fit of docs/analysis.md §4 (the paper's supplementary Methods). Pure functions of the
// steady-state points; fit_command.cpp reads summary.csv and writes fit.json and the landscape.
#pragma once
#include <cstdint>
#include <vector>

namespace thicket {

struct FitPoint {
  double zNL = 0, zL = 0, logEta = 0;  // Z_NL, Z_L and log10 eta_r of one state point
};

struct LossTerms {
  double collapse = 0, diverge = 0, total = 0;
  int tailPoints = 0;  // points in the diverging tail; fewer than 2: diverge is 0 (no line to fit)
};

// L_collapse: chi = a Z_NL + b Z_L, sorted; the mean |delta log10 eta_r| over consecutive points.
double collapseLoss(const std::vector<FitPoint>& p, double alpha, double beta);
// L_diverge: a line chi = s log10 eta + c fitted to the points with log10 eta_r > tailThreshold, evaluated
// at logEtaMax; |chi - 1|.
double divergeLoss(const std::vector<FitPoint>& p, double alpha, double beta, double tailThreshold,
                   double logEtaMax, int* tailPoints = nullptr);
LossTerms fitLoss(const std::vector<FitPoint>& p, double alpha, double beta, double tailThreshold, double logEtaMax);

// The q-quantile of the points' log10 eta_r (q = 0.5: the median; linear interpolation).
double logEtaQuantile(const std::vector<FitPoint>& p, double q);
// The diverging tail's threshold: the q-quantile of log10 eta_r, lowered where fewer than minPoints points lie
// above it to halfway between the minPoints-th and the next largest value (all points: below the smallest).
double tailThreshold(const std::vector<FitPoint>& p, double q, int minPoints);

struct Landscape {
  std::vector<double> alpha, beta;  // grid axes
  std::vector<double> loss;         // loss[ia * beta.size() + ib]
};
Landscape lossLandscape(const std::vector<FitPoint>& p, double alphaLo, double alphaHi, double betaLo, double betaHi,
                        int n, double tailThreshold, double logEtaMax);

struct BestFit {
  double alpha0 = 0, beta0 = 0, alphaErr = 0, betaErr = 0, covariance = 0;
  double lossMin = 0, alphaAtMin = 0, betaAtMin = 0, temperature = 0;
};
// Weighted first and second moments with w = exp(-(L - L_min)/T), T the loss spread of the best
// bestFraction of the grid points (docs/analysis.md §4; the paper says only "weighted second moments").
BestFit weightedMoments(const Landscape& l, double bestFraction);

struct JointFit {
  std::vector<double> alpha, beta;
  double loss = 0, smoothness = 0;
  int evaluations = 0;
};
// L_smooth: L_collapse of all mu's points pooled, each mu with its own (alpha_i, beta_i).
double pooledSmoothness(const std::vector<std::vector<FitPoint>>& perMu, const std::vector<double>& alpha,
                        const std::vector<double>& beta);
// The second layer: minimise sum_i (alpha_i - alpha0_i)^2 + (beta_i - beta0_i)^2 + L_smooth with
// Nelder-Mead from (alpha0, beta0), restarted from the best point with seeded perturbations.
JointFit secondLayer(const std::vector<std::vector<FitPoint>>& perMu, const std::vector<BestFit>& first, int restarts,
                     std::uint64_t seed);

}  // namespace thicket
