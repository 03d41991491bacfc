// libFuzzer helpers: the readers take file names, so each input is written to a per-process file in /dev/shm.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace thicket {

inline std::string fuzzFile(const uint8_t* data, size_t size, const char* suffix) {
  const std::string path = "/dev/shm/thicket_fuzz_" + std::to_string(getpid()) + suffix;
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace thicket
