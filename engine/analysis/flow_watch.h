// Whether a stress-controlled flow has stopped (docs/physics.md §7): the strain advanced over a trailing
// window of time against what the flow's own mean rate before the window would give. Negative-rate
// excursions and slow spells pass; a state whose strain no longer advances is shear-jammed.
#pragma once
#include <vector>

namespace thicket {

// The criterion's memory, kept in the loop state and the checkpoint. Samples (time, strain), oldest first;
// the first is the run's start and stays. negative*: the evaluations with a non-positive shear rate under
// stress control and the time the steps after them took.
struct FlowWatch {
  std::vector<double> time, strain;
  long negativeEvaluations = 0;
  double negativeTime = 0;
};

struct FlowVerdict {
  bool stopped = false;
  double window = 0, advance = 0, expected = 0;  // the window (time), the strain it advanced, the mean rate's
};

class StoppedFlowRule {
 public:
  // minWindow: the shortest window, in time (a multiple of the contact time 1/kn).
  explicit StoppedFlowRule(double minWindow) : minWindow_(minWindow) {}

  // A sample at the current time and strain (thinned to kSamples per window; those older than twice the
  // window dropped, the start kept).
  void add(FlowWatch& w, double time, double strain) const;
  // The strain over the time since the start (0 before any time has passed).
  static double meanRate(const FlowWatch& w);
  // Stopped: over the window W = max(minWindow, min(elapsed / 2, kWindowStrain / mean rate)) the strain
  // advanced at most kFraction of what the mean rate before the window gives over W (at most 0 when the
  // flow had not advanced before it). Never before 2 minWindow of time have passed.
  FlowVerdict verdict(const FlowWatch& w) const;

  static constexpr double kFraction = 0.01;     // of the mean rate's strain over the window
  static constexpr double kWindowStrain = 1.0;  // the longest window: the time the mean flow takes for this strain
  static constexpr int kSamples = 256;          // samples per window

 private:
  double window(const FlowWatch& w, double elapsed) const;
  double strainAt(const FlowWatch& w, double t) const;
  double minWindow_;
};

}  // namespace thicket
