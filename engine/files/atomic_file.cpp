#include "engine/files/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace thicket {
namespace {

void syncPath(const std::string& path, int flags) {
  const int fd = open(path.c_str(), flags);
  if (fd < 0) return;  // nothing to flush through (a directory some systems do not open)
  fsync(fd);
  close(fd);
}

}  // namespace

std::string atomicTempPath(const std::string& path) { return path + ".tmp." + std::to_string(getpid()); }

void commitAtomically(const std::string& tmp, const std::string& path) {
  syncPath(tmp, O_RDONLY);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot replace it (" + why + ")");
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  syncPath(dir.empty() ? "." : dir.string(), O_RDONLY | O_DIRECTORY);
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  replaceAtomically(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
    const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
    if (std::fclose(f) != 0 || !written) throw std::runtime_error(path + ": cannot write (disk full?)");
  });
}

}  // namespace thicket
