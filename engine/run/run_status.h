// How a run ended: the word summary.json and a sweep's summary.csv carry, and the exit status.
#pragma once

namespace thicket {

enum class RunStatus {
  kCompleted,            // reached run.strain_end
  kInterrupted,          // SIGINT or SIGTERM: resumable
  kOverlap,              // an overlap beyond run.overlap_limit
  kDiverged,             // a non-finite force, velocity, shear rate or stress
  kFactorisationFailed,  // R_FU not positive definite
  kTimestepCollapse,     // a step below run.dt_min
  kJammed,               // the shear rate stayed non-positive under stress control
  kWriteFailed,          // a file could not be written (a full disk)
};

inline const char* statusName(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kInterrupted: return "interrupted";
    case RunStatus::kOverlap: return "overlap";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kFactorisationFailed: return "factorisation_failed";
    case RunStatus::kTimestepCollapse: return "timestep_collapse";
    case RunStatus::kJammed: return "jammed";
    case RunStatus::kWriteFailed: return "write_failed";
  }
  return "unknown";
}

// 0 completed, 130 interrupted, 2 the physics (or the disk) stopped the run.
inline int exitCodeOf(RunStatus s) {
  return s == RunStatus::kCompleted ? 0 : s == RunStatus::kInterrupted ? 130 : 2;
}

// A run that continues from its own end (completed, interrupted) checkpoints where it stands; a failed one
// checkpoints the state kept from before the failure.
inline bool resumesFromItsEnd(RunStatus s) { return s == RunStatus::kCompleted || s == RunStatus::kInterrupted; }

}  // namespace thicket
