// The contact-list readers and the pebble game on what they accept: a result or an InputError.
#include "engine/files/contact_list_io.h"
#include "engine/files/packing_io.h"
#include "engine/analysis/pebble_game.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = thicket::fuzzFile(data, size, ".txt");
  for (const char* format : {"rigidlibrary-lattice", "rigidlibrary-sim"}) {
    try {
      const thicket::ContactList l = thicket::readContactList(path, format);
      if (l.particles <= 100000) thicket::playPebbleGame(l.particles, l.contacts);
    } catch (const thicket::InputError&) {
    }
  }
  return 0;
}
