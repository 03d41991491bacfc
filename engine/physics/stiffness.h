// Adaptive contact stiffness (contact.kn_scaling = "adaptive"): at every output record the stiffness moves
// toward the value that gives contact.target_overlap, on an exponentially weighted average of the maximum
// overlap (after LF_DEM's adjustContactModelParameters, docs/physics.md §7; here multiplicative, because the
// overlap goes as 1/kn at a given force).
#pragma once
#include <algorithm>
#include <cmath>

namespace thicket {

struct StiffnessController {
  double kn;
  double target;
  double memoryAverage = 0.05;    // strain over which the maximum overlap is averaged
  double memoryStiffness = 0.1;   // strain over which kn relaxes toward its target
  double knMin = 0.1, knMax = 1e8;
  double average = -1;            // the averaged maximum overlap (-1: none yet)

  // One record: the maximum overlap now and the strain since the last record. Returns the new kn.
  double update(double maxOverlap, double strainStep) {
    const double w = std::min(1.0, std::abs(strainStep) / memoryAverage);
    average = average < 0 ? maxOverlap : average + (maxOverlap - average) * w;
    if (average > 0) {
      const double relax = std::min(1.0, std::abs(strainStep) / memoryStiffness);
      kn = std::clamp(kn * std::pow(average / target, relax), knMin, knMax);
    }
    return kn;
  }
};

}  // namespace thicket
