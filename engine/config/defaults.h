// The defaults that follow from other keys (the preset, the flow control, the dimension), resolved in one
// function, each tuned value a named constant with its reason. Keys the user gave are kept; a sentinel value
// ("auto", a negative skin, a relax <= 0) counts as not given. Idempotent: called when a scene is loaded and
// again once an imported packing has set system.dimension.
#pragma once
#include <cmath>

#include "engine/config/scene.h"

namespace thicket {

// Stiffness under stress control, F0/a per unit sigma/sigma0. The paper preset: 200. Near jamming eta_r at
// LF_DEM's 53.05 fell to 0.4-0.7 of the paper's eta(chi) curve; at 200 the 2D study follows it within 7 % up
// to chi = 0.9 (docs/physics-choices.md). Stiffer contacts move the last points further toward it (800 at
// disp_max 1e-3: 0.89 of it on average over four packings where 200 gives 0.70) but need a smaller step
// than the default (at 800 disp_max 2e-3 leaves chi 0.009 +- 0.004 low), four times the steps. The lfdem
// preset: LF_DEM's 1000 in its stress units, 1000/(6 pi) = 53.05, the stiffness of the peer's parameter file.
constexpr double kStressKnDefault = 200.0;
constexpr double kStressKnLfdem = 1000.0 / (6 * M_PI);
// Stiffness under rate control (no stress scale to follow), F0/a.
constexpr double kRateKnDefault = 2000.0;
// The step in 2D: implicit springs at disp_max 2e-3 (Euler). Against an explicit reference at disp_max 2.5e-4
// (kn 200 per unit stress, 3 strain) it stays inside the reference's error bars near jamming and at low
// stress, where explicit springs at 1e-3 do not (eta_r 35 % low at mu = 0.1, phi = 0.82, sigma/sigma0 = 30;
// chi 0.010 low at sigma/sigma0 = 1), in 2.5-8x fewer steps; at sigma/sigma0 = 100 too, over three packings
// (eta_r -55 +- 60 against implicit springs at 5e-4; docs/performance.md, the step).
constexpr double kDispMaxImplicit2D = 2e-3;
// The step in 3D: implicit springs at 1e-3. 2e-3 is inside at sigma/sigma0 = 1 and 10 but at 100 (N = 300,
// mu = 1, phi = 0.55, three packings, against implicit springs at 5e-4) leaves chi 0.020 +- 0.005 low and
// eta_r 22 % low; 1e-3 stays inside (chi -0.005 +- 0.004, eta_r -52 +- 70), in 1.4-1.9x the steps of 2e-3.
constexpr double kDispMaxImplicit3D = 1e-3;
// Explicit springs (the predictor-corrector): the step of LF_DEM's parameter files.
constexpr double kDispMaxExplicit = 1e-3;
// Pair-list skin, units of a: the pattern lasts many steps, but its idle pairs fill the factor; with nested
// dissection 0.2 made the S2 step 1.20x faster than 0.5 (median of eight pairs); in 3D 0.1.
constexpr double kPairSkin2D = 0.2, kPairSkin3D = 0.1;
// CHOLMOD supernode amalgamation: with nested dissection a little pays in 2D (factorisation and solve 5 %
// less); 3D keeps CHOLMOD's own (1).
constexpr double kSupernodeRelax2D = 1.5, kSupernodeRelax3D = 1.0;

// 2D from this many particles on, block-Jacobi conjugate gradients instead of Cholesky: on steady packings
// (phi = 0.78, mu = 1, sigma/sigma0 = 10, 2 threads) Cholesky was 1.09x faster at N = 8000 and conjugate
// gradients 1.47x faster at 32 000 (148 iterations a solve, eta_r the same to 1e-9); the geometric middle.
constexpr long kConjugateGradientsFrom2D = 16000;

void resolveDefaults(Scene& s);

}  // namespace thicket
