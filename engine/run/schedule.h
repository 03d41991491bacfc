// When a stream writes (rheo.h5 records, traj.h5 snapshots): every `interval` of strain, every `steps`
// steps, or log-spaced in strain (`perDecade` points per decade from `interval` on). Strain 0 and the end
// of the run always write. `next` is the next strain (strain and log kinds) or step (steps kind).
#pragma once
#include <cmath>
#include <limits>

#include "engine/config/scene.h"

namespace thicket {

struct Schedule {
  using Kind = ScheduleKind;  // output.schedule, output.snapshot_schedule
  Kind kind = Kind::kStrain;
  double interval = 0.01;  // strain (kStrain), first point (kLog)
  long steps = 100;        // kSteps
  double perDecade = 10;   // kLog

  // The first target after the record at strain 0 of a run starting at strain0.
  double first(double strain0, long step0) const {
    if (kind == Kind::kSteps) return static_cast<double>(step0 + steps);
    return strain0 + interval;
  }
  bool due(double next, double strain, long step, double eps) const {
    return kind == Kind::kSteps ? static_cast<double>(step) >= next : strain >= next - eps;
  }
  // The target after writing at (strain, step), given the previous target.
  double after(double next, double strain0, double strain, long step) const {
    switch (kind) {
      case Kind::kSteps:
        return static_cast<double>(step + steps);
      case Kind::kLog: {
        const double ratio = std::pow(10.0, 1.0 / perDecade);
        double n = next;
        while (n <= strain + 1e-12 * std::max(1.0, std::abs(strain))) n = strain0 + (n - strain0) * ratio;
        return n;
      }
      default:
        return strain0 + (std::floor((strain - strain0) / interval + 1e-6) + 1) * interval;
    }
  }
  // The strain the time step should land on (none for the steps kind).
  double landing(double next) const {
    return kind == Kind::kSteps ? std::numeric_limits<double>::infinity() : next;
  }
};

}  // namespace thicket
