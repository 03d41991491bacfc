// A run directory's lock: a run holds DIR/.thicket.lock (flock) for as long as it writes there, so that
// `thicket repair` and the commands that repair on their way never touch the files of a live writer. The
// kernel drops the lock when the process dies, however it dies.
#pragma once
#include <string>

namespace thicket {

class RunLock {
 public:
  // Takes the lock; throws InputError when another live process holds it.
  explicit RunLock(const std::string& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

  // True when a live process holds the lock of dir (a run is writing there).
  static bool heldElsewhere(const std::string& dir);

 private:
  int fd_ = -1;
};

}  // namespace thicket
