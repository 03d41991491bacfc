// The size of the next step (docs/physics.md §4.7, §7): the adaptive rule, the shear-jamming reduction of
// disp_max under stress control, run.dt_max and run.dt_min, the implicit springs' linearisation step, and the
// landing on the next output strain. It decides; the loop moves.
#pragma once
#include <string>

#include "engine/config/scene.h"
#include "engine/io/checkpoint.h"
#include "engine/run/run_status.h"

namespace thicket {

// The adaptive step before output shortening: disp_max over the largest non-affine speed or contact
// sliding speed, and strain per step at most disp_max.
double adaptiveStep(double dispMax, double maxSpeed, double maxSliding, double shearRate);

struct StepChoice {
  bool ok = true;
  RunStatus stop = RunStatus::kCompleted;  // when !ok: why the run stops
  std::string reason;
  double dt = 0;
};

class StepControl {
 public:
  explicit StepControl(const Scene& s);
  // The step from the evaluation at the current strain; lands on `target` strain at most. Updates the loop
  // state it owns: disp_max (reduced on a non-positive rate under stress control) and the springs' step.
  // springStiffness: the normal stiffness in use (kn, F0/a), for the stopped-flow check of implicit springs
  // (0: no check).
  StepChoice choose(LoopState& L, double shearRate, double maxSpeed, double maxSliding, double strain,
                    double target, double springStiffness) const;

  // Shear jamming: each non-positive rate divides disp_max by this; below kJammedDispMax the run stops.
  static constexpr double kJammingReduction = 1.1, kJammedDispMax = 1e-6;
  // A flow that stops without its rate turning negative: speeds and shear rate go to zero together, the
  // adaptive step grows without bound, and implicit springs linearised over it (a dashpot kn dt) swamp the
  // resistance (kn dt reached 1e17 where a 2D run's factor failed). The run stops as jammed once kn dt would
  // pass this, some 10^8 times what a flowing run takes (kn dt is 10-1000 there).
  static constexpr double kStoppedSpringDashpot = 1e10;

 private:
  bool stressControlled_, implicitSprings_;
  double dtMax_, dtMin_;
};

}  // namespace thicket
