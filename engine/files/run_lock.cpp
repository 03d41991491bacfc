#include "engine/files/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "engine/core/errors.h"

namespace thicket {
namespace {

std::string lockPath(const std::string& dir) { return dir + "/.thicket.lock"; }

}  // namespace

RunLock::RunLock(const std::string& dir) {
  fd_ = open(lockPath(dir).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) return;  // a directory without room for the lock: run on unlocked (the writers will say more)
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    close(fd_);
    fd_ = -1;
    throw InputError(dir + ": another thicket process is writing this run directory");
  }
}

RunLock::~RunLock() {
  if (fd_ >= 0) close(fd_);  // closing drops the lock
}

bool RunLock::heldElsewhere(const std::string& dir) {
  const int fd = open(lockPath(dir).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_SH | LOCK_NB) != 0;
  close(fd);
  return held;
}

}  // namespace thicket
