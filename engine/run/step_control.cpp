#include "engine/run/step_control.h"

#include <algorithm>
#include <cmath>

namespace thicket {

double adaptiveStep(double dispMax, double maxSpeed, double maxSliding, double rate) {
  const double r = std::abs(rate), v = std::max(maxSpeed, maxSliding);
  double dt = v > 0 ? dispMax / v : (r > 0 ? dispMax / r : dispMax);
  if (dt * r > dispMax) dt = dispMax / r;
  return dt;
}

StepControl::StepControl(const Scene& s)
    : stressControlled_(s.control == Control::kStress), implicitSprings_(s.springs == Springs::kImplicit), dtMax_(s.dt_max),
      dtMin_(s.dt_min) {}

StepChoice StepControl::choose(LoopState& L, double shearRate, double maxSpeed, double maxSliding, double strain,
                               double target, double springStiffness) const {
  StepChoice c;
  if (stressControlled_ && shearRate <= 0) {  // LF_DEM's shear-jamming handler
    L.dispMax /= kJammingReduction;
    if (L.dispMax < kJammedDispMax) {
      c.ok = false;
      c.stop = RunStatus::kJammed;
      c.reason = "the shear rate stayed non-positive under stress control (disp_max fell below 1e-6)";
      return c;
    }
  }
  double dt = adaptiveStep(L.dispMax, maxSpeed, maxSliding, shearRate);
  if (dtMax_ > 0) dt = std::min(dt, dtMax_);
  if (stressControlled_ && implicitSprings_ && springStiffness * dt > kStoppedSpringDashpot) {
    c.ok = false;
    c.stop = RunStatus::kJammed;
    c.reason = "the flow stopped under stress control (the step grew to " + std::to_string(dt) +
               ", the implicit springs' kn dt past 1e10)";
    return c;
  }
  if (implicitSprings_) {
    // The springs of this evaluation were linearised over L.springDt (0 at the start: explicit). Never
    // step further than that; the next evaluation linearises over this one's adaptive step.
    const double rule = dt;
    if (L.springDt > 0) dt = std::min(dt, L.springDt);
    L.springDt = rule;
  }
  if (dtMin_ > 0 && dt < dtMin_) {
    c.ok = false;
    c.stop = RunStatus::kTimestepCollapse;
    c.reason = "the time step " + std::to_string(dt) + " fell below run.dt_min";
    return c;
  }
  if (shearRate > 0 && strain + shearRate * dt > target) dt = (target - strain) / shearRate;
  c.dt = dt;
  return c;
}

}  // namespace thicket
