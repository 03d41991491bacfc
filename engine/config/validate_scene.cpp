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
  require(s, s.dimension == 2 || s.dimension == 3, "system.dimension", "must be 2 or 3");
  if (s.configuration.empty()) {
    require(s, s.n >= 2 && s.n <= kMaxGeneratedParticles, "system.n",
            "must be between 2 and " + std::to_string(kMaxGeneratedParticles));
    const double maxPhi = s.dimension == 2 ? kMaxPhi2D : kMaxPhi3D;
    require(s, s.phi > 0 && s.phi <= maxPhi, "system.phi",
            std::string("must be in (0, ") + (s.dimension == 2 ? "0.835" : "0.635") + "] in " +
                std::to_string(s.dimension) + "D");
  }
  require(s, s.size_ratio >= 1 && s.size_ratio <= 4, "system.size_ratio", "must be in [1, 4]");
  require(s, s.number_fraction_large >= 0 && s.number_fraction_large <= 1, "system.number_fraction_large",
          "must be in [0, 1]");
  require(s, s.overlap_tolerance >= 0 && s.overlap_tolerance < 1, "system.overlap_tolerance", "must be in [0, 1)");
  if (s.control == Control::kStress) require(s, s.stress > 0, "flow.stress", "must be > 0");
  if (s.control == Control::kRate) require(s, s.rate > 0, "flow.rate", "must be > 0");
  require(s, s.mu >= 0, "contact.mu", "must be >= 0");
  require(s, s.kn > 0, "contact.kn", "must be > 0");
  require(s, s.kn_scaling != KnScaling::kStress || s.control == Control::kStress, "contact.kn_scaling",
          "= \"stress\" needs flow.control = \"stress\"");
  require(s, s.target_overlap > 0 && s.target_overlap < 0.5, "contact.target_overlap", "must be in (0, 0.5)");
  require(s, s.kt_ratio > 0, "contact.kt_ratio", "must be > 0");
  require(s, s.springs == Springs::kExplicit || s.integrator == Integrator::kEuler, "contact.springs",
          "= \"implicit\" needs run.integrator = \"euler\" (the springs are linearised over one Euler step)");
  if (s.model == LubricationChoice::kTangential)
    require(s, s.max_gap > 0 && s.max_gap < 1, "lubrication.max_gap",
            "must be in (0, 1) with the tangential model (the log terms turn negative at 1)");
  else
    require(s, s.max_gap >= 0, "lubrication.max_gap", "must be >= 0");
  require(s, s.regularization > 0 && s.regularization <= 1, "lubrication.regularization", "must be in (0, 1]");
  require(s, s.drag > 0, "lubrication.drag", "must be > 0 (without drag R_FU is singular)");
  require(s, s.strain_end >= 0, "run.strain_end", "must be >= 0");
  require(s, s.transient >= 0, "run.transient", "must be >= 0");
  require(s, s.disp_max > 0 && s.disp_max < 1, "run.disp_max", "must be in (0, 1)");
  require(s, s.dt_max <= 0 || s.dt_min <= 0 || s.dt_min < s.dt_max, "run.dt_min", "must be below run.dt_max");
  require(s, s.overlap_limit > 0 && s.overlap_limit < 2, "run.overlap_limit", "must be in (0, 2)");
  require(s, s.pair_skin <= 5, "run.pair_skin", "must be at most 5 (negative: the default for the dimension)");
  require(s, s.interval > 0, "output.interval", "must be > 0 (a schedule that never fires)");
  require(s, s.step_interval > 0, "output.step_interval", "must be > 0 (a schedule that never fires)");
  require(s, s.per_decade > 0, "output.per_decade", "must be > 0 (a schedule that never fires)");
  require(s, s.snapshot_step_interval > 0, "output.snapshot_step_interval", "must be > 0");
  require(s, s.snapshot_per_decade > 0, "output.snapshot_per_decade", "must be > 0");
  require(s, s.progress_seconds >= 0, "output.progress_seconds", "must be >= 0");
  require(s, s.checkpoint_minutes >= 0, "output.checkpoint_minutes", "must be >= 0 (0: only at the end)");
  require(s, s.checkpoint_steps >= 0, "output.checkpoint_steps", "must be >= 0 (0: off)");
  require(s, s.supernode_relax <= 0 || (s.supernode_relax >= 0.25 && s.supernode_relax <= 50),
          "solver.supernode_relax", "must be in [0.25, 50] (0 or below: the default for the dimension)");
  require(s, s.cg_tolerance > 0 && s.cg_tolerance <= 1e-4, "solver.cg_tolerance", "must be in (0, 1e-4]");
  require(s, s.cg_max_iterations >= 1 && s.cg_max_iterations <= 100000, "solver.cg_max_iterations",
          "must be in [1, 100000]");
  require(s, s.rattler_contacts >= 1 && s.rattler_contacts <= 12, "analysis.rattler_contacts",
          "must be in [1, 12] (a particle with fewer contacts is a rattler; 2 by default)");
  require(s, s.rigidity_interval >= 0, "analysis.rigidity_interval", "must be >= 0 (0: off)");
  require(s, s.snapshot_interval >= 0, "output.snapshot_interval", "must be >= 0 (0: no snapshots)");
}

}  // namespace thicket
