// checkpoint.h5: everything needed to continue a run bit for bit (the loop's counters, schedule and
// histories as named entries that the run loop fills, engine/run/loop_state.h; the particles and the pair
// list with every per-pair field), written atomically (engine/files/atomic_file.h) from one field table
// (checkpoint.cpp). Part of the HDF5 doorway.
#pragma once
#include <string>
#include <vector>

#include "engine/physics/dynamics_state.h"

namespace thicket {

constexpr int kCheckpointVersion = 10;  // the only version read; another is refused with a message

// The loop's part of a checkpoint, under /loop: named integers, reals and series, in the order the loop's
// own field table gives (engine/run/loop_state.cpp).
struct LoopRecord {
  enum class Kind { kInteger, kReal, kSeries };
  struct Entry {
    std::string name;
    Kind kind;
    long integer = 0;
    double real = 0;
    std::vector<double> series;
  };
  std::vector<Entry> entries;
};

struct CheckpointFile {
  std::string scene;  // the resolved scene without the keys a resume may change
  LoopRecord loop;
  DynamicsState dyn;
};

void writeCheckpointFile(const std::string& path, const CheckpointFile& c);
// Reads the loop entries named in `loop` (their values are filled in). Throws InputError: unreadable,
// truncated or corrupt file, or another format version.
CheckpointFile readCheckpointFile(const std::string& path, const LoopRecord& loop);

}  // namespace thicket
