#include "engine/io/h5_reader.h"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>

#include "engine/core/errors.h"
#include "engine/io/hdf5_handle.h"

namespace thicket {
namespace {

// Opens for reading, as a SWMR reader first (a file left open for writing by a killed run reads too).
H5Handle openForReading(const std::string& path) {
  quietHdf5Errors();
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  if (id < 0) id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(path + ": not a readable HDF5 file");
  return h5File(id);
}

template <typename T>
T readAttribute(hid_t object, const char* name, hid_t type, T fallback) {
  if (H5Aexists(object, name) <= 0) return fallback;
  const H5Handle a = h5Attribute(H5Aopen(object, name, H5P_DEFAULT));
  T v = fallback;
  if (a.valid()) H5Aread(a, type, &v);
  return v;
}

template <typename T>
std::vector<T> readAll(hid_t parent, const std::string& name, hid_t type, const std::string& path) {
  const H5Handle d = h5Dataset(H5Dopen2(parent, name.c_str(), H5P_DEFAULT));
  if (!d.valid()) throw InputError(path + ": no dataset " + name + " (not a thicket traj.h5?)");
  const hssize_t n = H5Sget_simple_extent_npoints(h5Space(H5Dget_space(d)));
  std::vector<T> v(n > 0 ? n : 0);
  const herr_t st = n > 0 ? H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) : 0;
  if (st < 0) throw InputError(path + ": cannot read " + name);
  return v;
}

// The spring forces of a contact snapshot group, when it has them (thicket writes them; older files and
// LF_DEM's do not): c.normalForce and c.tangentialForce, checked against the states' length.
void readContactForces(hid_t g, const std::string& path, const char* name, ContactNetwork& c) {
  if (H5Lexists(g, "normal_force", H5P_DEFAULT) <= 0 || H5Lexists(g, "tangential_force", H5P_DEFAULT) <= 0) return;
  c.normalForce = readAll<double>(g, "normal_force", H5T_NATIVE_DOUBLE, path);
  const std::vector<double> ft = readAll<double>(g, "tangential_force", H5T_NATIVE_DOUBLE, path);
  if (c.normalForce.size() != c.state.size() || ft.size() != 3 * c.state.size())
    throw InputError(path + ": " + name + ": the contact forces differ in length from the states");
  for (std::size_t p = 0; p < c.state.size(); ++p) c.tangentialForce.emplace_back(ft[3 * p], ft[3 * p + 1], ft[3 * p + 2]);
}

}  // namespace

TrajContacts readTrajContacts(const std::string& path, long snapshot) {
  const H5Handle f = openForReading(path);
  TrajContacts t;
  t.list.source = path;
  t.list.particles = static_cast<int>(readAll<double>(f, "particles/trajectory/radius", H5T_NATIVE_DOUBLE, path).size());
  for (;; ++t.snapshots) {
    char name[32];
    std::snprintf(name, sizeof name, "contacts/%06ld", t.snapshots);
    if (H5Lexists(f, "contacts", H5P_DEFAULT) <= 0 || H5Lexists(f, name, H5P_DEFAULT) <= 0) break;
  }
  if (t.snapshots == 0) throw InputError(path + ": no contact snapshots under /contacts");
  t.snapshot = snapshot < 0 ? t.snapshots + snapshot : snapshot;
  if (t.snapshot < 0 || t.snapshot >= t.snapshots)
    throw InputError(path + ": snapshot " + std::to_string(snapshot) + " out of range (the file has " +
                     std::to_string(t.snapshots) + ")");
  char name[32];
  std::snprintf(name, sizeof name, "contacts/%06ld", t.snapshot);
  const H5Handle g = h5Group(H5Gopen2(f, name, H5P_DEFAULT));
  if (!g.valid()) throw InputError(path + ": cannot open " + name);
  const std::vector<int> i = readAll<int>(g, "i", H5T_NATIVE_INT, path), j = readAll<int>(g, "j", H5T_NATIVE_INT, path),
                         state = readAll<int>(g, "state", H5T_NATIVE_INT, path);
  t.strain = readAttribute<double>(g, "strain", H5T_NATIVE_DOUBLE, t.strain);
  if (i.size() != j.size() || i.size() != state.size()) throw InputError(path + ": " + name + ": i, j, state differ in length");
  for (size_t k = 0; k < i.size(); ++k) {
    if (i[k] < 0 || j[k] < 0 || i[k] >= t.list.particles || j[k] >= t.list.particles || i[k] == j[k])
      throw InputError(path + ": " + name + ": contact " + std::to_string(k) + " has bad indices " +
                       std::to_string(i[k]) + ", " + std::to_string(j[k]));
    t.list.contacts.push_back({i[k], j[k], bondsOfState(state[k])});
  }
  t.network.i = i;
  t.network.j = j;
  t.network.state = state;
  t.network.strain = t.strain;
  readContactForces(g, path, name, t.network);
  const H5Handle box = h5Group(H5Gopen2(f, "particles/trajectory/box", H5P_DEFAULT));
  const int dimension = box.valid() ? readAttribute<int>(box, "thicket_dimension", H5T_NATIVE_INT, 0) : 0;
  if (dimension > 0) {
    t.monolayer = dimension == 2;
  } else {  // files from before the attribute: a monolayer has a zero y edge
    const std::vector<double> edges = readAll<double>(f, "particles/trajectory/box/edges/value", H5T_NATIVE_DOUBLE, path);
    t.monolayer = edges.size() >= static_cast<size_t>(9 * (t.snapshot + 1)) && edges[9 * t.snapshot + 4] == 0.0;
  }
  return t;
}

StoredObservables readObservables(const std::string& path, const std::vector<std::string>& names) {
  const H5Handle f = openForReading(path);
  StoredObservables o;
  bool first = true;
  for (const std::string& n : names) {
    const std::string group = "observables/" + n;
    if (H5Lexists(f, "observables", H5P_DEFAULT) <= 0) throw InputError(path + ": no /observables (not a rheo.h5?)");
    if (H5Lexists(f, group.c_str(), H5P_DEFAULT) <= 0) continue;
    std::vector<double> v = readAll<double>(f, group + "/value", H5T_NATIVE_DOUBLE, path);
    if (first) {
      const std::vector<long long> step = readAll<long long>(f, group + "/step", H5T_NATIVE_LLONG, path);
      o.step.assign(step.begin(), step.end());
      o.time = readAll<double>(f, group + "/time", H5T_NATIVE_DOUBLE, path);
      first = false;
    }
    // a killed writer may leave one series a record longer than another: keep the common records
    const std::size_t n0 = std::min({v.size(), o.step.size(), o.time.size()});
    v.resize(n0);
    o.value[n] = std::move(v);
  }
  std::size_t common = std::min(o.step.size(), o.time.size());
  for (const auto& [n, v] : o.value) common = std::min(common, v.size());
  o.step.resize(common);
  o.time.resize(common);
  for (auto& [n, v] : o.value) v.resize(common);
  return o;
}

std::vector<ContactNetwork> readContactNetworks(const std::string& path, int* particles) {
  const H5Handle f = openForReading(path);
  const int n = static_cast<int>(readAll<double>(f, "particles/trajectory/radius", H5T_NATIVE_DOUBLE, path).size());
  if (particles) *particles = n;
  std::vector<ContactNetwork> out;
  if (H5Lexists(f, "contacts", H5P_DEFAULT) <= 0) return out;
  for (long k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "contacts/%06ld", k);
    if (H5Lexists(f, name, H5P_DEFAULT) <= 0) break;
    const H5Handle g = h5Group(H5Gopen2(f, name, H5P_DEFAULT));
    if (!g.valid()) break;
    ContactNetwork c;
    try {
      c.i = readAll<int>(g, "i", H5T_NATIVE_INT, path);
      c.j = readAll<int>(g, "j", H5T_NATIVE_INT, path);
      c.state = readAll<int>(g, "state", H5T_NATIVE_INT, path);
      readContactForces(g, path, name, c);
    } catch (const InputError&) {  // a snapshot a killed run left half written ends the list
      break;
    }
    c.step = readAttribute<long long>(g, "step", H5T_NATIVE_LLONG, 0);
    c.time = readAttribute<double>(g, "time", H5T_NATIVE_DOUBLE, 0.0);
    c.strain = readAttribute<double>(g, "strain", H5T_NATIVE_DOUBLE, 0.0);
    if (c.i.size() != c.j.size() || c.i.size() != c.state.size())
      throw InputError(path + ": " + name + ": i, j, state differ in length");
    for (std::size_t p = 0; p < c.i.size(); ++p)
      if (c.i[p] < 0 || c.j[p] < 0 || c.i[p] >= n || c.j[p] >= n || c.i[p] == c.j[p])
        throw InputError(path + ": " + name + ": contact " + std::to_string(p) + " has bad indices");
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace thicket
