// Range and consistency checks of a scene: each message names the key, where it was set, and what is expected.
#include <cmath>

#include "engine/config/config.h"
#include "engine/core/limits.h"
#include "engine/core/errors.h"

namespace thicket {
namespace {

void require(const Scene& s, bool ok, const std::string& key, const std::string& expected) {
  if (!ok) throw InputError(s.locate(key) + ": key '" + key + "' " + expected);
}

}  // namespace

void validateScene(Scene& s) {
  checkKeyRanges(s);
  require(s, s.dimension == 2 || s.dimension == 3, "system.dimension", "must be 2 or 3");
  if (s.configuration.empty()) {
    require(s, s.n >= 2 && s.n <= kMaxGeneratedParticles, "system.n",
            "must be between 2 and " + std::to_string(kMaxGeneratedParticles));
    const double maxPhi = s.dimension == 2 ? kMaxPhi2D : kMaxPhi3D;
    require(s, s.phi > 0 && s.phi <= maxPhi, "system.phi",
            std::string("must be in (0, ") + (s.dimension == 2 ? "0.835" : "0.635") + "] in " +
                std::to_string(s.dimension) + "D");
  }
  if (s.control == Control::kStress) require(s, s.stress > 0, "flow.stress", "must be > 0");
  if (s.control == Control::kRate) require(s, s.rate > 0, "flow.rate", "must be > 0");
  require(s, s.rolling.mu == 0 || s.friction.mu > 0, "contact.mu_rolling",
          "needs sliding friction (contact.mu > 0): a rolling spring lives on a frictional contact");
  require(s, s.kn_scaling != KnScaling::kStress || s.control == Control::kStress, "contact.kn_scaling",
          "= \"stress\" needs flow.control = \"stress\"");
  require(s, s.springs == Springs::kExplicit || s.integrator == Integrator::kEuler, "contact.springs",
          "= \"implicit\" needs run.integrator = \"euler\" (the springs are linearised over one Euler step)");
  if (s.model == LubricationModel::kTangential)
    require(s, s.max_gap > 0 && s.max_gap < 1, "lubrication.max_gap",
            "must be in (0, 1) with the tangential model (the log terms turn negative at 1)");
  else
    require(s, s.max_gap >= 0, "lubrication.max_gap", "must be >= 0");
  require(s, s.dt_max <= 0 || s.dt_min <= 0 || s.dt_min < s.dt_max, "run.dt_min", "must be below run.dt_max");
  require(s, s.supernode_relax <= 0 || (s.supernode_relax >= 0.25 && s.supernode_relax <= 50),
          "solver.supernode_relax", "must be in [0.25, 50] (0 or below: the default for the dimension)");
}

}  // namespace thicket
