// Reading back what the engine wrote to HDF5 (the doorway's reading half): contact snapshots of a traj.h5
// for `thicket rigidity`, and 2-D float arrays for `thicket fit`'s landscape file.
#pragma once
#include <string>
#include <vector>

#include "engine/contact_list_io.h"

namespace thicket {

struct TrajContacts {
  ContactList list;      // bonds from the contact states (pebble_game.h bondsOfState)
  long snapshots = 0;    // snapshots in the file
  long snapshot = 0;     // the one read
  bool monolayer = true; // box ly = 0
  double strain = 0;
};

// snapshot < 0 counts from the end (-1: the last). Throws InputError naming the file.
TrajContacts readTrajContacts(const std::string& path, long snapshot);

}  // namespace thicket
