// Files that a reader sees whole or not at all: written to PATH.tmp.<pid>, flushed to disk (fsync), renamed
// over PATH, and the directory entry flushed too. A crash leaves the old file or the new one, never half.
#pragma once
#include <string>

namespace thicket {

// The temporary name beside path that the writer uses (another process writing the same path has its own).
std::string atomicTempPath(const std::string& path);
// fsync tmp, rename it to path, fsync the directory. Throws std::runtime_error naming path.
void commitAtomically(const std::string& tmp, const std::string& path);
// text as the whole content of path. Throws std::runtime_error naming path (disk full, no permission).
void writeFileAtomically(const std::string& path, const std::string& text);
// A file another library writes: produce(tmp) writes it, then commitAtomically; tmp is removed on a throw.
template <class Produce>
void replaceAtomically(const std::string& path, const Produce& produce);

}  // namespace thicket

#include <cstdio>

template <class Produce>
void thicket::replaceAtomically(const std::string& path, const Produce& produce) {
  const std::string tmp = atomicTempPath(path);
  try {
    produce(tmp);
    commitAtomically(tmp, path);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}
