// The defaults that follow from other keys (the preset, the flow control, the dimension), resolved in one
// function, each tuned value a named constant with its reason. Keys the user gave are kept; a sentinel value
// ("auto", a negative skin, a relax <= 0) counts as not given. Idempotent: called when a scene is loaded and
// again once an imported packing has set system.dimension.
#pragma once
#include <cmath>

#include "engine/config/scene.h"

namespace thicket {

// Each constant below is the fastest setting the measurements showed accurate; the measurements are in the
// doc named beside it.

// Stiffness under stress control, F0/a per unit sigma/sigma0, both dimensions: the slope of the 2D study
// and the 3D alpha, beta meet the paper's at 800, not at 200 (docs/physics-choices.md, contact stiffness).
// The lfdem preset: LF_DEM's 1000 in its stress units, 1000/(6 pi).
constexpr double kStressKnDefault = 800.0;
constexpr double kStressKnLfdem = 1000.0 / (6 * M_PI);
// Stiffness under rate control (no stress scale to follow), F0/a.
constexpr double kRateKnDefault = 2000.0;
// The step with implicit springs (Euler) at kStepKnReference per unit stress or softer: inside a converged
// reference's error bars where explicit springs at 1e-3 are not (docs/performance.md, the step).
constexpr double kDispMaxImplicit2D = 2e-3;
constexpr double kDispMaxImplicit3D = 1e-3;
// Stiffer contacts take the step times sqrt(kStepKnReference / kn) (docs/performance.md, the step).
constexpr double kStepKnReference = 200.0;
double implicitStep(int dimension, KnScaling scaling, double kn);
// Explicit springs (the predictor-corrector): the step of LF_DEM's parameter files.
constexpr double kDispMaxExplicit = 1e-3;
// Pair-list skin, units of a: a long-lived pattern against idle pairs in the factor (docs/performance.md).
constexpr double kPairSkin2D = 0.2, kPairSkin3D = 0.1;
// CHOLMOD supernode amalgamation: a little pays in 2D with nested dissection; 3D keeps CHOLMOD's own
// (docs/performance.md).
constexpr double kSupernodeRelax2D = 1.5, kSupernodeRelax3D = 1.0;
// The conjugate gradients' tolerance: 1e-6 is accurate in 3D at fewer iterations than 1e-8; in 2D it biased
// eta_r against the exact solves, so 2D keeps 1e-8 (docs/performance.md, the solve's tolerance).
constexpr double kCgTolerance2D = 1e-8, kCgTolerance3D = 1e-6;
// The preconditioner of those solves (docs/performance.md, the 3D solve).
constexpr Preconditioner kPreconditioner2D = Preconditioner::kBlockJacobi, kPreconditioner3D = Preconditioner::kBlockJacobi;
// 2D from this many particles on, block-Jacobi conjugate gradients instead of Cholesky: where the two cross
// at two threads on sheared packings (docs/performance.md, bench/solver_crossover.py). A run's bits must not
// depend on its thread count, so the choice follows the runs that use the cores.
constexpr long kConjugateGradientsFrom2D = 7000;

void resolveDefaults(Scene& s);

}  // namespace thicket
