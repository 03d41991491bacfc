#include "engine/run/run_outputs.h"

#include "engine/run/records.h"

namespace thicket {

RunOutputs::RunOutputs(const Scene& s, const std::string& outDir, const std::string& resolved,
                       const std::string& version, const std::vector<double>& radius, bool twoD,
                       const LoopState* resume) {
  const bool rigidity = twoD && s.rigidity_interval > 0, traj = s.snapshot_interval > 0;
  if (resume) {
    rheo_ = ObservableWriter::resume(outDir + "/rheo.h5", observableInfos(), resolved, version, resume->records);
    if (rigidity)
      rigidity_ = ObservableWriter::resume(outDir + "/rigidity.h5", rigidityInfos(), resolved, version,
                                           resume->rigidityRecords);
    if (traj) traj_ = TrajectoryWriter::resume(outDir + "/traj.h5", radius, version, twoD ? 2 : 3, resume->snapshots);
  } else {
    rheo_ = std::make_unique<ObservableWriter>(outDir + "/rheo.h5", observableInfos(), resolved, version);
    if (rigidity) rigidity_ = std::make_unique<ObservableWriter>(outDir + "/rigidity.h5", rigidityInfos(), resolved, version);
    if (traj) traj_ = std::make_unique<TrajectoryWriter>(outDir + "/traj.h5", radius, version, twoD ? 2 : 3);
  }
}

void RunOutputs::flush() {
  rheo_->flush();
  if (rigidity_) rigidity_->flush();
}

void RunOutputs::flushEverySecond(double wallSeconds, bool now) {
  if (!now && wallSeconds - lastFlush_ <= 1.0) return;
  flush();
  lastFlush_ = wallSeconds;
}

}  // namespace thicket
