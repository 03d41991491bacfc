// The size of the next step (docs/physics.md §4.7, §7): the adaptive rule, the reduction of disp_max while
// the rate is negative under stress control, the stopped-flow verdict, run.dt_max and run.dt_min, the
// implicit springs' step cap and linearisation step, and the landing on the next output strain. It decides;
// the loop moves.
#pragma once
#include <string>

#include "engine/config/scene.h"
#include "engine/run/loop_state.h"
#include "engine/analysis/flow_watch.h"
#include "engine/run/run_status.h"

namespace thicket {

// The adaptive step before output shortening: disp_max over the largest non-affine speed or contact
// sliding speed, and strain per step at most disp_max.
double adaptiveStep(double dispMax, double maxSpeed, double maxSliding, double shearRate);

// What the step is chosen from: the evaluation at the current state and where the run stands.
struct StepInputs {
  double shearRate = 0, maxSpeed = 0, maxSliding = 0;
  double time = 0, strain = 0;
  double target = 0;  // the strain to land on at most
  double kn = 0;      // the normal stiffness in use (F0/a): the contact time 1/kn
};

// The rule that set a step (summary.json's step_limits, timing.txt): disp_max over the fastest particle's
// non-affine speed or over the fastest sliding, disp_max over the shear rate, the implicit springs' caps
// (the mean rate, the contact time) and linearisation step, run.dt_max, and the landing on a record or the end.
enum class StepLimit { kParticleSpeed, kSlidingSpeed, kShearRate, kMeanRate, kContactTime, kSpringStep, kDtMax, kLanding, kCount };
const char* stepLimitName(StepLimit l);

struct StepChoice {
  bool ok = true;
  RunStatus stop = RunStatus::kCompleted;  // when !ok: why the run stops
  std::string reason;
  double dt = 0;
  StepLimit limit = StepLimit::kParticleSpeed;
};

class StepControl {
 public:
  explicit StepControl(const Scene& s);
  // The step from the evaluation at the current state. Updates the loop state it owns: disp_max (reduced
  // while the rate is non-positive under stress control, restored once it is positive), the flow watch and
  // the springs' step.
  StepChoice choose(LoopState& L, const StepInputs& in) const;
  // The stopped-flow rule at stiffness kn (its shortest window is kWindowContactTimes / kn).
  static StoppedFlowRule flowRule(double kn) { return StoppedFlowRule(kWindowContactTimes / kn); }

  // While the rate is non-positive each evaluation divides disp_max by this, down to kNegativeFloor times
  // the scene's; a positive rate restores it.
  static constexpr double kNegativeReduction = 1.1, kNegativeFloor = 0.1;
  // The stopped-flow rule's shortest window, in contact times 1/kn.
  static constexpr double kWindowContactTimes = 1e4;
  // The implicit springs' largest step, in contact times 1/kn (run.step_cap): a dashpot kn dt far beyond
  // any flowing run's, and far below where a factor loses its precision.
  static constexpr double kCapContactTimes = 1e4;

 private:
  bool stressControlled_, implicitSprings_, stepCap_;
  double dtMax_, dtMin_;
};

}  // namespace thicket
