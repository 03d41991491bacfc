// The packing readers (LF_DEM text and the project's own format): a packing or an InputError.
#include "engine/files/packing_io.h"
#include "engine/physics/neighbors.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = thicket::fuzzFile(data, size, ".dat");
  try {
    const thicket::Packing p = thicket::readPacking(path);
    if (p.size() <= 2000) thicket::largestOverlap(p);
  } catch (const thicket::InputError&) {
  }
  return 0;
}
