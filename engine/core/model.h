// The physical model of a run as plain data: every switch of docs/physics.md that a scene can set.
#pragma once
#include "kernels/contact_force.h"

namespace thicket {

enum class LubricationModel { kNone, kNormal, kTangential };

struct Model {
  LubricationModel lubrication = LubricationModel::kTangential;
  double maxGap = 0.5;       // xi_max: lubrication cutoff in reduced gap (docs/physics.md §2.1)
  double delta = 1e-3;       // regularisation of the gap, units of abar (§2.2)
  double drag = 1.0;         // one-body Stokes drag multiplier (sd_coeff, §2.5)
  double kn = 2000.0;        // normal stiffness actually used, F0/a (§3.2)
  double relaxationTime = 1e-3;  // contact dashpot t_r, t*; <= 0: lubrication value at contact (§3.6)
  bool friction = false;     // tangential contact forces (mu > 0); off: no stretch is tracked
  friction::Parameters frictionLaw;  // law, cap, mu, kt, F0 (docs/physics.md §3.3-§3.4)
  repulsion::Parameters repulsion;  // F_R0, lambda (docs/physics.md §3.7); off by default
  rolling::Parameters rolling;      // mu_r and the cap (docs/physics.md §3.8); off by default; kr from krRatio
  double krRatio = 0.5;             // kr/kn: the rolling spring follows the normal stiffness in use
  bool einstein = true;      // (1 + 5 phi/2) on the solvent stress (§5.3)
  bool rotationalYH = true;  // Y^H (paper) or Y^M (LF_DEM) in the rotational stresslet (§2.7)
  // contact.springs = "implicit": the step dt over which the springs are taken implicitly in the next
  // evaluation (kernels/contact.h, SpringStep); 0: explicit springs, as LF_DEM
  double springStep = 0;

  contact::Laws contactLaws() const {
    contact::Laws l{kn, friction, frictionLaw, repulsion, rolling};
    l.rolling.kr = krRatio * kn;
    return l;
  }
  bool tangential() const { return lubrication == LubricationModel::kTangential; }
  double rangeFactor() const { return 2.0 + maxGap; }
};

// The implicit-spring coefficients of a contact in the given state (zero with explicit springs).
inline contact::SpringStep springStepOf(const Model& m, int state, double abar) {
  if (m.springStep <= 0) return {};
  const double ct = state == contact::kLocked ? m.frictionLaw.kt * abar * m.springStep : 0.0;
  return {m.kn * abar * m.springStep, ct};
}

}  // namespace thicket
