// checkpoint.h5: everything needed to continue a run bit for bit (the loop's counters and schedule, the
// particles, the pair list with every per-pair field, the analyzer histories), written atomically
// (engine/files/atomic_file.h) from one field table (checkpoint.cpp). Part of the HDF5 doorway.
#pragma once
#include <string>
#include <vector>

#include "engine/physics/dynamics_state.h"
#include "engine/analysis/flow_watch.h"
#include "engine/analysis/steady_state.h"

namespace thicket {

constexpr int kCheckpointVersion = 10;  // the only version read; another is refused with a message

struct LoopState {
  long step = 0;
  double strain0 = 0, nextOut = 0, nextSnapshot = 0, dispMax = 0, lastDt = 0, lastRecordStrain = 0;
  double stiffnessAverage = -1;
  double sceneDispMax = 0;  // run.disp_max the run was started or last continued with
  double springDt = 0;       // contact.springs = "implicit": the step the next evaluation linearises over
  long records = 0, snapshots = 0, rigidityRecords = 0;
  double nextRigidity = -1;  // < 0: at the first record
  History hist;
  FlowWatch watch;           // stress control: the stopped-flow criterion's samples and the negative-rate count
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
