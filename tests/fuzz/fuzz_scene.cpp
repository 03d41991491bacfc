// The scene parser and its checks: any input is a scene or an InputError, never a crash or another exception.
#include "engine/config/config.h"
#include "engine/files/packing_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = thicket::fuzzFile(data, size, ".toml");
  try {
    thicket::loadScene(path, {});
  } catch (const thicket::InputError&) {
  }
  try {
    thicket::loadSweep(path);
  } catch (const thicket::InputError&) {
  }
  return 0;
}
