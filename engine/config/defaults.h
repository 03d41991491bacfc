// The defaults that follow from other keys (the preset, the flow control, the dimension), resolved in one
// function, each tuned value a named constant with its reason. Keys the user gave are kept; a sentinel value
// ("auto", a negative skin, a relax <= 0) counts as not given. Idempotent: called when a scene is loaded and
// again once an imported packing has set system.dimension.
#pragma once
#include <cmath>

#include "engine/config/scene.h"

namespace thicket {

// Stiffness under stress control, F0/a per unit sigma/sigma0 (docs/physics-choices.md, contact stiffness),
// 800 in both dimensions. Near jamming eta_r still rises with the stiffness (2D, mu = 0.1, phi = 0.83,
// sigma/sigma0 = 0.3: 594, 850, 1057 at 200, 800, 1600), so no affordable stiffness is the rigid limit. 2D:
// at 800 the whole study's slope of log eta_r against log(1 - chi) is the paper's (-2.00 +- 0.03 against
// -1.49 at 200), chi at eta_r = 100 stays 0.71 and eta_r follows the paper's curve up to chi = 0.95. 3D: at
// 800 the fitted alpha, beta of all three mu come within 0.008 of 1/6 and 1/Z_J(mu) (at 200: up to 0.013 and
// 0.029 off) and chi at eta_r = 100 falls from 0.723 to 0.712 (docs/study-3d.md). 2-4x the steps of 200. The
// lfdem preset: LF_DEM's 1000 in its stress units, 1000/(6 pi) = 53.05, the stiffness of the peer's
// parameter file.
constexpr double kStressKnDefault = 800.0;
constexpr double kStressKnLfdem = 1000.0 / (6 * M_PI);
// Stiffness under rate control (no stress scale to follow), F0/a.
constexpr double kRateKnDefault = 2000.0;
// The step with implicit springs (Euler), at the stiffness kStepKnReference per unit stress or softer.
// 2D 2e-3: against an explicit reference at disp_max 2.5e-4 (kn 200, 3 strain) it stays inside the
// reference's error bars near jamming and at low stress, where explicit springs at 1e-3 do not (eta_r 35 %
// low at mu = 0.1, phi = 0.82, sigma/sigma0 = 30), and at sigma/sigma0 = 100 over three packings. 3D 1e-3:
// 2e-3 is inside at sigma/sigma0 = 1 and 10 but at 100 (N = 300, mu = 1, phi = 0.55, three packings, against
// 5e-4) leaves chi 0.020 +- 0.005 low; 1e-3 stays inside (docs/performance.md, the step).
constexpr double kDispMaxImplicit2D = 2e-3;
constexpr double kDispMaxImplicit3D = 1e-3;
// Stiffer contacts than kStepKnReference per unit stress take the step times sqrt(reference / kn): at 800
// (2D, mu = 0.1, phi = 0.82, sigma/sigma0 = 3, four packings) 2e-3 left chi 0.007 +- 0.004 and eta_r 133 +- 75
// below 5e-4, 1e-3 is inside (chi -0.001 +- 0.005, eta_r -21 +- 89). 3D at 800 (mu = 1, phi = 0.55, three
// packings): the rule's 5e-4 against 1e-3, which falls below it at sigma/sigma0 = 10 and 100 (eta_r -36 +- 26,
// -70 +- 91) for 1.2-1.3x fewer steps.
constexpr double kStepKnReference = 200.0;
double implicitStep(int dimension, KnScaling scaling, double kn);
// Explicit springs (the predictor-corrector): the step of LF_DEM's parameter files.
constexpr double kDispMaxExplicit = 1e-3;
// Pair-list skin, units of a: the pattern lasts many steps, but its idle pairs fill the factor; with nested
// dissection 0.2 made the S2 step 1.20x faster than 0.5 (median of eight pairs); in 3D 0.1.
constexpr double kPairSkin2D = 0.2, kPairSkin3D = 0.1;
// CHOLMOD supernode amalgamation: with nested dissection a little pays in 2D (factorisation and solve 5 %
// less); 3D keeps CHOLMOD's own (1).
constexpr double kSupernodeRelax2D = 1.5, kSupernodeRelax3D = 1.0;

// The conjugate gradients' tolerance. 3D 1e-6: on five packings at sigma/sigma0 = 100 (N = 300, mu = 1,
// phi = 0.55) inside 1e-8's error bars at 0.65x the iterations (kn 200), and on three at kn 800 (0.71x);
// 1e-5, inside on the 3D frontier, is biased at sigma/sigma0 = 1 (chi +0.009 on each of three packings) and
// let one of three collapse at 100 (kn 800). 2D 1e-8: at 1e-6 eta_r came out above the
// exact (Cholesky) runs twice, +54 +- 35 over three N = 3000 packings (phi = 0.76, sigma/sigma0 = 100) and
// +44 +- 24 on the N = 500 frontier, chi +0.004 and +0.007, so 1e-6 is not shown accurate in 2D
// (docs/performance.md, the solve's tolerance).
constexpr double kCgTolerance2D = 1e-8, kCgTolerance3D = 1e-6;
// 2D from this many particles on, block-Jacobi conjugate gradients (at kCgTolerance2D) instead of Cholesky:
// on sheared packings (phi = 0.78, mu = 1, sigma/sigma0 = 10; bench/solver_crossover.py, quiet machine,
// thicket 7023e93) conjugate gradients over Cholesky per step at 2 threads 1.41x at N = 4000, 1.10x at 6000
// and 0.89x at 8000 (114 iterations a solve), the ratio crossing 1 near 6800; at 1 thread the serial
// factorisation wins to beyond 8000 (1.54x there, 16b0cc3). The choice cannot follow the thread count (a
// run's bits would), so it follows the runs that use the cores.
constexpr long kConjugateGradientsFrom2D = 7000;

void resolveDefaults(Scene& s);

}  // namespace thicket
