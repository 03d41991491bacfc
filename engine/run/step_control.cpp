#include "engine/run/step_control.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace thicket {

double adaptiveStep(double dispMax, double maxSpeed, double maxSliding, double rate) {
  const double r = std::abs(rate), v = std::max(maxSpeed, maxSliding);
  double dt = v > 0 ? dispMax / v : (r > 0 ? dispMax / r : dispMax);
  if (dt * r > dispMax) dt = dispMax / r;
  return dt;
}

const char* stepLimitName(StepLimit l) {
  switch (l) {
    case StepLimit::kParticleSpeed: return "particle_speed";
    case StepLimit::kSlidingSpeed: return "sliding_speed";
    case StepLimit::kShearRate: return "shear_rate";
    case StepLimit::kMeanRate: return "mean_rate_cap";
    case StepLimit::kContactTime: return "contact_time_cap";
    case StepLimit::kSpringStep: return "spring_step";
    case StepLimit::kDtMax: return "dt_max";
    case StepLimit::kLanding: return "landing";
    default: return "?";
  }
}

StepControl::StepControl(const Scene& s)
    : stressControlled_(s.control == Control::kStress), implicitSprings_(s.springs == Springs::kImplicit),
      stepCap_(s.step_cap), dtMax_(s.dt_max), dtMin_(s.dt_min) {}

StepChoice StepControl::choose(LoopState& L, const StepInputs& in) const {
  StepChoice c;
  const bool negative = stressControlled_ && in.shearRate <= 0;
  if (stressControlled_) {
    L.dispMax = negative ? std::max(L.dispMax / kNegativeReduction, kNegativeFloor * L.sceneDispMax) : L.sceneDispMax;
    const StoppedFlowRule rule = flowRule(in.kn);
    rule.add(L.watch, in.time, in.strain);
    const FlowVerdict v = rule.verdict(L.watch);
    if (v.stopped) {
      char b[256];
      std::snprintf(b, sizeof b,
                    "the flow stopped under stress control: strain %.3g over the last %.4g time units, where "
                    "the mean rate before them gives %.3g",
                    v.advance, v.window, v.expected);
      c.ok = false;
      c.stop = RunStatus::kJammed;
      c.reason = b;
      return c;
    }
  }
  double dt = adaptiveStep(L.dispMax, in.maxSpeed, in.maxSliding, in.shearRate);
  const double v = std::max(in.maxSpeed, in.maxSliding);
  if (v <= 0 || dt < L.dispMax / v)
    c.limit = StepLimit::kShearRate;
  else
    c.limit = in.maxSliding > in.maxSpeed ? StepLimit::kSlidingSpeed : StepLimit::kParticleSpeed;
  auto cap = [&](double bound, StepLimit why) {
    if (bound < dt) {
      dt = bound;
      c.limit = why;
    }
  };
  if (dtMax_ > 0) cap(dtMax_, StepLimit::kDtMax);
  if (implicitSprings_) {
    if (stepCap_) {
      // a slow spell is integrated at the step of the flow it belongs to: the strain per step at the mean
      // rate at most disp_max, the step at most kCapContactTimes contact times
      const double mean = StoppedFlowRule::meanRate(L.watch);
      if (mean > 0) cap(L.dispMax / mean, StepLimit::kMeanRate);
      cap(kCapContactTimes / in.kn, StepLimit::kContactTime);
    }
    // The springs of this evaluation were linearised over L.springDt (0 at the start: explicit). Never
    // step further than that; the next evaluation linearises over this one's step.
    const double rule = dt;
    if (L.springDt > 0) cap(L.springDt, StepLimit::kSpringStep);
    L.springDt = rule;
  }
  if (dtMin_ > 0 && dt < dtMin_) {
    c.ok = false;
    c.stop = RunStatus::kTimestepCollapse;
    c.reason = "the time step " + std::to_string(dt) + " fell below run.dt_min";
    return c;
  }
  if (in.shearRate > 0 && in.strain + in.shearRate * dt > in.target) {
    dt = (in.target - in.strain) / in.shearRate;
    c.limit = StepLimit::kLanding;
  }
  if (negative) {
    ++L.watch.negativeEvaluations;
    L.watch.negativeTime += dt;
  }
  c.dt = dt;
  return c;
}

}  // namespace thicket
