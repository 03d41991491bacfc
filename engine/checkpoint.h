// checkpoint.h5: everything needed to continue a run bit for bit (the loop's counters and schedule, the
// particles, the pair list with every per-pair field, the analyzer histories), written atomically
// (write to .tmp, fsync, rename). Part of the HDF5 doorway.
#pragma once
#include <string>
#include <vector>

#include "engine/pairs.h"
#include "engine/particles.h"
#include "engine/steady_state.h"

namespace thicket {

constexpr int kCheckpointVersion = 6;  // 2: rigidity records; 3: the reused factor's matrix; 4: spring_dt; 5: particle labels; 6: the pair list built ahead (2-5 still read)

struct LoopState {
  long step = 0;
  double strain0 = 0, nextOut = 0, nextSnapshot = 0, dispMax = 0, lastDt = 0, lastRecordStrain = 0;
  double stiffnessAverage = -1;
  double sceneDispMax = 0;  // run.disp_max the run was started or last continued with
  double springDt = 0;       // contact.springs = "implicit": the step the next evaluation linearises over
  long records = 0, snapshots = 0, rigidityRecords = 0;
  double nextRigidity = -1;  // < 0: at the first record
  History hist;
};

// The next pair list on its way (engine/list_ahead.h): the steps until it replaces the current list (0:
// none), the positions and Lees-Edwards offset it is built from, and the non-affine motion and strain since.
struct ListAheadState {
  long steps = 0;
  std::vector<Vec3> x, drift;
  double offset = 0, strain = 0;
};

struct DynamicsState {
  Packing packing;
  double time = 0, strainSinceRebuild = 0, kn = 0, kt = 0;
  long rebuilds = 0, analyses = 0;
  std::vector<Vec3> drift;
  PairSet pairs;  // scalars and touch lists are rebuilt from the list and the radii
  std::vector<double> factorValues;  // factor reuse: the matrix of the current factor (empty: none)
  long factorAge = 0;
  ListAheadState lookahead;   // a resumed run builds the same list again
  double skinUsedBefore = 0;  // the current list's skin used after the last move
};

struct Checkpoint {
  std::string scene;  // the resolved scene without run.strain_end (a resumed run may go further)
  LoopState loop;
  DynamicsState dyn;
};

void writeCheckpoint(const std::string& path, const Checkpoint& c);
// Throws InputError: unreadable, truncated or corrupt file, or another format version.
Checkpoint readCheckpoint(const std::string& path);

}  // namespace thicket
