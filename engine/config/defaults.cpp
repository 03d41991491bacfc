#include "engine/config/defaults.h"

namespace thicket {

void resolveDefaults(Scene& s) {
  const bool lfdem = s.preset == "lfdem";
  const bool twoD = s.dimension == 2;
  auto given = [&](const char* key) { return s.given.count(key) > 0; };
  // the lfdem preset: LF_DEM's stresslet and friction cap, no Einstein term (docs/physics-choices.md)
  if (!given("model.einstein")) s.einstein = !lfdem;
  if (!given("model.rotational_stresslet")) s.rotational_stresslet = lfdem ? "YM" : "YH";
  if (!given("contact.friction_cap")) s.friction_cap = lfdem ? "mu_fn_minus_f0" : "mu_fn";
  if (!given("contact.kn_scaling")) s.kn_scaling = s.control == "stress" ? "stress" : "none";
  if (!given("contact.kn")) s.kn = s.kn_scaling == "stress" ? kStressKnDefault : kRateKnDefault;
  // the solver per dimension (docs/performance.md)
  if (!given("run.pair_skin") || s.pair_skin < 0) s.pair_skin = twoD ? kPairSkin2D : kPairSkin3D;
  if (!given("solver.ordering") || s.solver_ordering == "auto") s.solver_ordering = twoD ? "nesdis" : "default";
  if (!given("solver.supernode_relax") || s.supernode_relax <= 0)
    s.supernode_relax = twoD ? kSupernodeRelax2D : kSupernodeRelax3D;
  // In 3D block-Jacobi conjugate gradients beat the factorisation at every size measured (2.1-6.2x up to
  // N = 500, 11-13x on S3, 1 and 2 threads); in 2D Cholesky stays faster (S2 1.2x).
  if (!given("solver.linear") || s.solver_linear == "auto") s.solver_linear = twoD ? "cholesky" : "cg";
}

}  // namespace thicket
