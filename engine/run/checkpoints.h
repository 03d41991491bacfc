// The run's checkpoints: written on their schedule (output.checkpoint_minutes, output.checkpoint_steps) and at
// the end, and, for a run the physics stops, the state kept at most kRollbackSteps steps before the failure
// (a few more when a list built ahead was on its way: the run loop keeps states without one)
// (the failing state itself would fail again on resume).
#pragma once
#include <string>

#include "engine/run/loop_state.h"

namespace thicket {

class Checkpoints {
 public:
  static constexpr long kRollbackSteps = 200;

  Checkpoints(std::string path, std::string sceneKey) : path_(std::move(path)), sceneKey_(std::move(sceneKey)) {}

  bool rollbackDue(long step) const { return !rollback_.valid || step - rollback_.loop.step >= kRollbackSteps; }
  void keepRollback(const LoopState& L, DynamicsState dyn) {
    rollback_.loop = L;
    rollback_.dyn = std::move(dyn);
    rollback_.valid = true;
  }
  bool haveRollback() const { return rollback_.valid; }
  const LoopState& rollbackLoop() const { return rollback_.loop; }
  const DynamicsState& rollbackDynamics() const { return rollback_.dyn; }

  void write(const LoopState& L, const DynamicsState& dyn) const { writeCheckpoint(path_, Checkpoint{sceneKey_, L, dyn}); }
  void writeRollback() const { write(rollback_.loop, rollback_.dyn); }

 private:
  struct Rollback {
    bool valid = false;
    LoopState loop;
    DynamicsState dyn;
  };
  std::string path_, sceneKey_;
  Rollback rollback_;
};

}  // namespace thicket
