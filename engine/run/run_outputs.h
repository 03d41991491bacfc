// The files a run streams: rheo.h5 (a record per output), rigidity.h5 (2D, the pebble game) and traj.h5
// (snapshots), created for a new run or reopened at the checkpoint's counts for a resumed one, and flushed
// at least every second of wall time so that a reader sees the run as it goes.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "engine/config/scene.h"
#include "engine/core/particles.h"
#include "engine/run/loop_state.h"
#include "engine/io/h5_writer.h"

namespace thicket {

class RunOutputs {
 public:
  // resume: the checkpoint's loop state (its record and snapshot counts), or nullptr for a new run.
  RunOutputs(const Scene& s, const std::string& outDir, const std::string& resolvedScene, const std::string& version,
             const std::vector<double>& radiusInInputOrder, bool twoD, const LoopState* resume);

  void record(long step, double time, const std::vector<double>& values) { rheo_->append(step, time, values); }
  bool rigidity() const { return rigidity_ != nullptr; }
  void rigidityRecord(long step, double time, const std::vector<double>& values) { rigidity_->append(step, time, values); }
  bool trajectory() const { return traj_ != nullptr; }
  TrajectoryWriter& traj() { return *traj_; }

  void flush();
  // Flushes when a second of wall time has passed since the last flush, or when `now` says so.
  void flushEverySecond(double wallSeconds, bool now);

 private:
  std::unique_ptr<ObservableWriter> rheo_, rigidity_;
  std::unique_ptr<TrajectoryWriter> traj_;
  double lastFlush_ = 0;
};

}  // namespace thicket
