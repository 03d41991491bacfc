#include "engine/config/defaults.h"

#include <algorithm>

namespace thicket {

double implicitStep(int dimension, KnScaling scaling, double kn) {
  const double base = dimension == 2 ? kDispMaxImplicit2D : kDispMaxImplicit3D;
  if (scaling != KnScaling::kStress || kn <= kStepKnReference) return base;
  return base * std::sqrt(kStepKnReference / kn);
}

void resolveDefaults(Scene& s) {
  const bool lfdem = s.preset == Preset::kLfdem;
  const bool twoD = s.dimension == 2;
  auto given = [&](const char* key) { return s.given.count(key) > 0; };
  // the lfdem preset: LF_DEM's stresslet and friction cap, no Einstein term (docs/physics-choices.md)
  if (!given("model.einstein")) s.einstein = !lfdem;
  if (!given("model.rotational_stresslet")) s.rotational_stresslet = lfdem ? RotationalStresslet::kYM : RotationalStresslet::kYH;
  if (!given("contact.friction_cap")) s.friction.cap = lfdem ? friction::Cap::kMuFnMinusF0 : friction::Cap::kMuFn;
  if (!given("contact.rolling_cap")) s.rolling.cap = lfdem ? rolling::Cap::kLfdem : rolling::Cap::kLoad;
  if (!given("contact.kn_scaling")) s.kn_scaling = s.control == Control::kStress ? KnScaling::kStress : KnScaling::kNone;
  if (!given("contact.kn"))
    s.kn = s.kn_scaling != KnScaling::kStress ? kRateKnDefault
           : lfdem                           ? kStressKnLfdem
                                             : kStressKnDefault;
  // the spring scheme and the step (docs/performance.md, the frontier)
  if (!given("contact.springs"))
    s.springs = s.integrator == Integrator::kEuler ? Springs::kImplicit : Springs::kExplicit;
  // the lfdem preset steps at most as LF_DEM does: at the larger implicit step its high-stress flows stopped
  // where LF_DEM's flowed (docs/physics-choices.md, stopped flows)
  if (!given("run.disp_max"))
    s.disp_max = s.springs != Springs::kImplicit ? kDispMaxExplicit
                 : lfdem ? std::min(kDispMaxExplicit, implicitStep(s.dimension, s.kn_scaling, s.kn))
                         : implicitStep(s.dimension, s.kn_scaling, s.kn);
  // the solver per dimension (docs/performance.md)
  if (!given("run.pair_skin") || s.pair_skin < 0) s.pair_skin = twoD ? kPairSkin2D : kPairSkin3D;
  if (!given("solver.ordering") || s.solver_ordering == SolverOrdering::kAuto) s.solver_ordering = twoD ? SolverOrdering::kNesdis : SolverOrdering::kDefault;
  if (!given("solver.supernode_relax") || s.supernode_relax <= 0)
    s.supernode_relax = twoD ? kSupernodeRelax2D : kSupernodeRelax3D;
  // In 3D block-Jacobi conjugate gradients beat the factorisation at every size measured (2.1-6.2x up to
  // N = 500, 11-13x on S3, 1 and 2 threads); in 2D Cholesky is faster below kConjugateGradientsFrom2D.
  if (!given("solver.linear") || s.solver_linear == LinearSolve::kAuto)
    s.solver_linear = twoD && s.n < kConjugateGradientsFrom2D ? LinearSolve::kCholesky : LinearSolve::kCg;
  if (!given("solver.cg_tolerance")) s.cg_tolerance = twoD ? kCgTolerance2D : kCgTolerance3D;
  if (!given("solver.preconditioner") || s.cg_preconditioner == Preconditioner::kAuto)
    s.cg_preconditioner = twoD ? kPreconditioner2D : kPreconditioner3D;
}

}  // namespace thicket
