#include "engine/run/loop_state.h"

#include <utility>

#include "engine/core/errors.h"
#include "engine/io/checkpoint.h"

namespace thicket {
namespace {

// The history series of the loop, in file order.
constexpr std::pair<const char*, std::vector<double> History::*> kHistory[] = {
    {"strain", &History::strain},         {"time", &History::time},
    {"shear_rate", &History::shearRate},  {"viscosity", &History::viscosity},
    {"Z_L", &History::ZL},                {"Z_NL", &History::ZNL},
    {"chi", &History::chi},               {"activation", &History::activation},
    {"sliding", &History::sliding},       {"rigidity_strain", &History::rigidityStrain},
    {"s_max_fraction", &History::sMaxFraction}};

// The loop's field table: the /loop entries of checkpoint.h5, for the writer (L = const LoopState) and the
// reader (L = LoopState). Io provides integer, real and reals.
template <class Io, class L>
void loopFields(Io& io, L& s) {
  io.integer("step", s.step);
  io.integer("records", s.records);
  io.integer("snapshots", s.snapshots);
  io.integer("rigidity_records", s.rigidityRecords);
  io.real("strain0", s.strain0);
  io.real("next_out", s.nextOut);
  io.real("next_snapshot", s.nextSnapshot);
  io.real("next_rigidity", s.nextRigidity);
  io.real("disp_max", s.dispMax);
  io.real("last_dt", s.lastDt);
  io.real("last_record_strain", s.lastRecordStrain);
  io.real("stiffness_average", s.stiffnessAverage);
  io.real("scene_disp_max", s.sceneDispMax);
  io.real("spring_dt", s.springDt);
  for (const auto& [name, series] : kHistory) io.reals(name, s.hist.*series);
  io.reals("watch_time", s.watch.time);
  io.reals("watch_strain", s.watch.strain);
  io.integer("negative_evaluations", s.watch.negativeEvaluations);
  io.real("negative_time", s.watch.negativeTime);
}

struct ToRecord {
  LoopRecord r;
  template <class T>
  void integer(const char* n, const T& v) { r.entries.push_back({n, LoopRecord::Kind::kInteger, static_cast<long>(v), 0, {}}); }
  void real(const char* n, double v) { r.entries.push_back({n, LoopRecord::Kind::kReal, 0, v, {}}); }
  void reals(const char* n, const std::vector<double>& v) { r.entries.push_back({n, LoopRecord::Kind::kSeries, 0, 0, v}); }
};

struct FromRecord {
  const LoopRecord& r;
  std::size_t k = 0;
  const LoopRecord::Entry& next() { return r.entries.at(k++); }
  template <class T>
  void integer(const char*, T& v) { v = static_cast<T>(next().integer); }
  void real(const char*, double& v) { v = next().real; }
  void reals(const char*, std::vector<double>& v) { v = next().series; }
};

LoopRecord recordOf(const LoopState& s) {
  ToRecord t;
  loopFields(t, s);
  return std::move(t.r);
}

}  // namespace

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  writeCheckpointFile(path, CheckpointFile{c.scene, recordOf(c.loop), c.dyn});
}

Checkpoint readCheckpoint(const std::string& path) {
  CheckpointFile f = readCheckpointFile(path, recordOf(LoopState{}));
  Checkpoint c;
  c.scene = std::move(f.scene);
  FromRecord from{f.loop};
  loopFields(from, c.loop);
  c.dyn = std::move(f.dyn);
  if (c.loop.hist.time.size() != c.loop.hist.strain.size() || c.loop.watch.time.size() != c.loop.watch.strain.size())
    throw InputError(path + ": inconsistent array sizes: the checkpoint is corrupt");
  return c;
}

}  // namespace thicket
