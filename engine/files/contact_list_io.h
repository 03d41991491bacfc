// Contact lists for the pebble game (docs/sweeps-and-fit.md, rigid clusters): RigidLibrary's lattice files
// (comma-separated, 1-based "i,j,nx,ny,fullmobi") and simulation files (whitespace, 0-based
// "i j nx ny fullmobi fn ft x"), where fullmobi 0 is a locked contact and 1 a sliding one. The /contacts
// snapshots of a traj.h5 are read in h5_reader.cpp.
#pragma once
#include <string>
#include <vector>

#include "engine/analysis/pebble_game.h"

namespace thicket {

struct ContactList {
  int particles = 0;  // the largest index + 1, or what the file says (traj.h5)
  std::vector<RigidContact> contacts;
  std::string source;
};

// format: "rigidlibrary-lattice" or "rigidlibrary-sim". Throws InputError naming the file and line.
ContactList readContactList(const std::string& path, const std::string& format);

}  // namespace thicket
