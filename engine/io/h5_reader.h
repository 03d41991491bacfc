// Reading back what the engine wrote to HDF5 (the doorway's reading half): contact snapshots of a traj.h5
// for `thicket rigidity`, and 2-D float arrays for `thicket fit`'s landscape file.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "engine/files/contact_list_io.h"
#include "kernels/vec.h"

namespace thicket {

struct ContactNetwork {
  long step = 0;
  double time = 0, strain = 0;
  std::vector<int> i, j, state;
  std::vector<double> normalForce;  // the spring forces of a thicket snapshot (empty from LF_DEM's int_ files)
  std::vector<Vec3> tangentialForce;
};

struct TrajContacts {
  ContactList list;      // bonds from the contact states (pebble_game.h bondsOfState)
  long snapshots = 0;    // snapshots in the file
  long snapshot = 0;     // the one read
  bool monolayer = true; // box ly = 0
  double strain = 0;
  ContactNetwork network;  // the snapshot's contacts: states, and the spring forces where the file has them
};

// snapshot < 0 counts from the end (-1: the last). Throws InputError naming the file.
TrajContacts readTrajContacts(const std::string& path, long snapshot);

// Observables of an H5MD file written by ObservableWriter (rheo.h5, rigidity.h5): the step and time of the
// records and the values of the names asked for that the file has (missing names are left out).
struct StoredObservables {
  std::vector<long> step;
  std::vector<double> time;
  std::map<std::string, std::vector<double>> value;
  bool has(const std::string& name) const { return value.count(name) > 0; }
};
StoredObservables readObservables(const std::string& path, const std::vector<std::string>& names);

// Every /contacts snapshot of a traj.h5 (pairs in contact, with their states), and the particle count.
std::vector<ContactNetwork> readContactNetworks(const std::string& path, int* particles);

}  // namespace thicket
