// thicket rigidity FILE: the (3,3) pebble game on a contact list, printed as JSON (docs/outputs.md,
// docs/commands.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "engine/analysis/analyzer.h"
#include "engine/app/commands.h"
#include "engine/config/config.h"
#include "engine/run/run.h"
#include "engine/io/h5_reader.h"
#include "engine/files/json.h"
#include "engine/core/errors.h"

namespace thicket {
namespace {

std::string detectFormat(const std::string& path) {
  if (path.size() > 3 && path.compare(path.size() - 3, 3, ".h5") == 0) return "traj-h5";
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open");
  std::string line;
  while (std::getline(f, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos && line[line.find_first_not_of(" \t")] != '#')
      return line.find(',') != std::string::npos ? "rigidlibrary-lattice" : "rigidlibrary-sim";
  throw InputError(path + ": empty file");
}

// The bonds of one traj.h5 snapshot under LF_DEM's output labels: the run's friction law (its
// scene.resolved.toml) applied once more to each sliding contact's stored forces.
std::vector<RigidContact> lfdemOutputBonds(const std::string& path, const TrajContacts& t) {
  const std::string scene = (std::filesystem::path(path).parent_path() / "scene.resolved.toml").string();
  if (!std::filesystem::exists(scene))
    throw InputError(path + ": --labels lfdem_output needs the run's scene.resolved.toml beside it (" + scene + ")");
  const friction::Parameters law = modelOf(loadScene(scene, {})).frictionLaw;
  const ContactNetwork& n = t.network;
  if (!n.state.empty() && n.normalForce.empty())
    throw InputError(path + ": snapshot " + std::to_string(t.snapshot) + " holds no contact forces to relabel from");
  const std::vector<int> state = lfdemOutputStates(n.state, n.normalForce, n.tangentialForce, law);
  std::vector<RigidContact> bonds;
  for (std::size_t k = 0; k < state.size(); ++k) bonds.push_back({n.i[k], n.j[k], bondsOfState(state[k])});
  return bonds;
}

}  // namespace

int rigidityCommand(const RigidityRequest& q) {
  const std::string format = q.format.empty() ? detectFormat(q.path) : q.format;
  ContactList list;
  JsonObject j;
  j.string("source", q.path).string("format", format);
  if (format == "traj-h5") {
    const TrajContacts t = readTrajContacts(q.path, q.snapshot);
    if (!t.monolayer)
      throw InputError(q.path + ": a 3D run; the (3,3) pebble game is for 2D disks, and no deterministic pebble "
                       "game exists for 3D frictional spheres, so thicket does not run one");
    list = t.list;
    if (q.labels == "lfdem_output") list.contacts = lfdemOutputBonds(q.path, t);
    j.string("labels", q.labels);
    j.integer("snapshot", t.snapshot).integer("snapshots", t.snapshots).number("strain", t.strain);
  } else {
    list = readContactList(q.path, format);
  }
  if (q.particles > 0) {
    if (q.particles < list.particles)
      throw InputError("--particles " + std::to_string(q.particles) + " is below the largest index + 1 in " + q.path +
                       " (" + std::to_string(list.particles) + ")");
    list.particles = q.particles;
  }
  const RigidityResult r = playPebbleGame(list.particles, list.contacts);
  j.integer("particles", r.particles).integer("contacts", r.contacts).integer("bonds", r.bonds);
  j.integer("redundant_bonds", r.redundantBonds).integer("free_pebbles", r.freePebbles);
  j.integer("s_max", r.sMax()).number("s_max_fraction", r.particles ? double(r.sMax()) / r.particles : 0.0);
  j.numbers("clusters", r.clusterSizes);
  if (q.contacts) {
    std::vector<int> flat;  // i, j, state of each frictional contact (bonds 2: locked, 1: sliding)
    for (const RigidContact& c : list.contacts)
      if (c.bonds > 0) flat.insert(flat.end(), {c.i, c.j, c.bonds == 2 ? 2 : 3});
    j.numbers("contact_list", flat);
  }
  if (q.members) {
    JsonObject m;
    for (size_t c = 0; c < r.clusterSizes.size(); ++c) {
      std::vector<int> disks;
      for (int x = 0; x < r.particles; ++x)
        if (r.clusterOf[x] == static_cast<int>(c)) disks.push_back(x);
      m.numbers(std::to_string(c), disks);
    }
    j.object("members", m);
  }
  std::cout << j.text();
  return 0;
}

}  // namespace thicket
