// The run loop's own state (its counters, schedule, step, histories and the stopped-flow watch) and the
// checkpoint of a run: this state and the dynamics', through the checkpoint file (engine/io/checkpoint.h),
// whose /loop entries come from this state's field table (loop_state.cpp).
#pragma once
#include <string>

#include "engine/analysis/flow_watch.h"
#include "engine/analysis/steady_state.h"
#include "engine/physics/dynamics_state.h"

namespace thicket {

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
  std::string scene;  // the resolved scene without the keys a resume may change (checkpointSceneKey)
  LoopState loop;
  DynamicsState dyn;
};

void writeCheckpoint(const std::string& path, const Checkpoint& c);
// Throws InputError: unreadable, truncated or corrupt file, or another format version.
Checkpoint readCheckpoint(const std::string& path);

}  // namespace thicket
