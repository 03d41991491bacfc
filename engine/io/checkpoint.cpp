#include "engine/io/checkpoint.h"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "engine/core/errors.h"

namespace thicket {
namespace {

// A checksum over every dataset written (FNV-1a of name and bytes, summed over datasets so that the
// order does not matter). The writer reads the file back and compares: HDF5 has been seen to close a file
// on a full disk without an error and with zeros in place of data, and a resume must never read such a file.
thread_local std::uint64_t tDigest = 0;

void digest(const char* name, const void* data, std::size_t bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char* c = name; *c; ++c) h = (h ^ static_cast<unsigned char>(*c)) * 1099511628211ull;
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) h = (h ^ b[k]) * 1099511628211ull;
  tDigest += h;
}

void put(hid_t g, const char* name, hid_t type, const void* data, hsize_t rows, hsize_t cols) {
  const hsize_t dims[2] = {rows, cols};
  const hid_t space = H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr);
  const hid_t d = H5Dcreate2(g, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t st = (d >= 0 && rows > 0) ? H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
  if (d >= 0) H5Dclose(d);
  H5Sclose(space);
  if (d < 0 || st < 0) throw std::runtime_error(std::string("checkpoint: cannot write ") + name + " (disk full?)");
  if (rows > 0) digest(name, data, rows * cols * H5Tget_size(type));
}
void putD(hid_t g, const char* n, const std::vector<double>& v) { put(g, n, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1); }
void putI(hid_t g, const char* n, const std::vector<int>& v) { put(g, n, H5T_NATIVE_INT, v.data(), v.size(), 1); }
void putV(hid_t g, const char* n, const std::vector<Vec3>& v) {
  put(g, n, H5T_NATIVE_DOUBLE, v.empty() ? nullptr : v[0].data(), v.size(), 3);
}
void putS(hid_t g, const char* n, double v) { put(g, n, H5T_NATIVE_DOUBLE, &v, 1, 1); }
void putL(hid_t g, const char* n, long v) {
  const long long x = v;
  put(g, n, H5T_NATIVE_LLONG, &x, 1, 1);
}

struct Reader {
  std::string path;
  hsize_t rows(hid_t g, const char* name, hsize_t cols) const {
    const hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0) throw InputError(path + ": missing '" + name + "': truncated or not a thicket checkpoint");
    const hid_t s = H5Dget_space(d);
    hsize_t dims[2] = {0, 1};
    const int rank = H5Sget_simple_extent_dims(s, dims, nullptr);
    H5Sclose(s);
    H5Dclose(d);
    if ((cols > 1) != (rank == 2) || (rank == 2 && dims[1] != cols))
      throw InputError(path + ": '" + name + "' has the wrong shape");
    return dims[0];
  }
  void read(hid_t g, const char* name, hid_t type, void* out) const {
    const hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    const hid_t space = H5Dget_space(d);
    const hssize_t points = H5Sget_simple_extent_npoints(space);
    H5Sclose(space);
    const herr_t st = H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out);
    H5Dclose(d);
    if (st < 0 || points < 0) throw InputError(path + ": cannot read '" + name + "': the checkpoint is corrupt");
    digest(name, out, static_cast<std::size_t>(points) * H5Tget_size(type));
  }
  std::vector<double> d(hid_t g, const char* n) const {
    std::vector<double> v(rows(g, n, 1));
    if (!v.empty()) read(g, n, H5T_NATIVE_DOUBLE, v.data());
    return v;
  }
  std::vector<int> i(hid_t g, const char* n) const {
    std::vector<int> v(rows(g, n, 1));
    if (!v.empty()) read(g, n, H5T_NATIVE_INT, v.data());
    return v;
  }
  std::vector<Vec3> v3(hid_t g, const char* n) const {
    std::vector<Vec3> v(rows(g, n, 3));
    if (!v.empty()) read(g, n, H5T_NATIVE_DOUBLE, v[0].data());
    return v;
  }
  double s(hid_t g, const char* n) const {
    const auto v = d(g, n);
    if (v.size() != 1) throw InputError(path + ": '" + n + "' is not a scalar");
    return v[0];
  }
  long l(hid_t g, const char* n) const {
    if (rows(g, n, 1) != 1) throw InputError(path + ": '" + n + "' is not a scalar");
    long long x;
    read(g, n, H5T_NATIVE_LLONG, &x);
    return static_cast<long>(x);
  }
};

const char* kHistory[] = {"strain", "time", "shear_rate", "viscosity", "Z_L", "Z_NL", "chi", "activation", "sliding",
                          "rigidity_strain", "s_max_fraction"};
constexpr int kHistorySeries = 11;
std::vector<double>* historySeries(History& h, int k) {
  std::vector<double>* s[] = {&h.strain, &h.time,      &h.shearRate, &h.viscosity,      &h.ZL,          &h.ZNL,
                              &h.chi,    &h.activation, &h.sliding, &h.rigidityStrain, &h.sMaxFraction};
  return s[k];
}

}  // namespace

void writeCheckpoint(const std::string& path, const Checkpoint& c) {
  const std::string tmp = path + ".tmp";
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(tmp + ": cannot create the checkpoint");
  tDigest = 0;
  try {
    putL(f, "format_version", kCheckpointVersion);
    const std::vector<int> scene(c.scene.begin(), c.scene.end());
    putI(f, "scene", scene);
    const LoopState& L = c.loop;
    const hid_t lg = H5Gcreate2(f, "loop", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    putL(lg, "step", L.step);
    putL(lg, "records", L.records);
    putL(lg, "snapshots", L.snapshots);
    putL(lg, "rigidity_records", L.rigidityRecords);
    for (auto [n, v] : {std::pair{"strain0", L.strain0}, {"next_out", L.nextOut}, {"next_snapshot", L.nextSnapshot}, {"next_rigidity", L.nextRigidity},
                        {"disp_max", L.dispMax}, {"last_dt", L.lastDt}, {"last_record_strain", L.lastRecordStrain},
                        {"stiffness_average", L.stiffnessAverage}, {"scene_disp_max", L.sceneDispMax}, {"spring_dt", L.springDt}})
      putS(lg, n, v);
    History h = L.hist;
    for (int k = 0; k < kHistorySeries; ++k) putD(lg, kHistory[k], *historySeries(h, k));
    H5Gclose(lg);
    const DynamicsState& D = c.dyn;
    const hid_t dg = H5Gcreate2(f, "dynamics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    putL(dg, "dimension", D.packing.dimension);
    putD(dg, "box", {D.packing.box.lx, D.packing.box.ly, D.packing.box.lz, D.packing.box.offset});
    for (auto [n, v] : {std::pair{"strain", D.packing.strain}, {"time", D.time}, {"strain_since_rebuild", D.strainSinceRebuild},
                        {"kn", D.kn}, {"kt", D.kt}})
      putS(dg, n, v);
    putL(dg, "rebuilds", D.rebuilds);
    putL(dg, "analyses", D.analyses);
    putV(dg, "position", D.packing.position);
    putD(dg, "radius", D.packing.radius);
    putI(dg, "label", D.packing.label);  // input index of each particle (run.particle_order); empty: the same
    putV(dg, "drift", D.drift);
    const PairSet& p = D.pairs;
    putI(dg, "pair_first", p.list.first);
    putI(dg, "pair_second", p.list.second);
    for (auto [n, v] : {std::pair{"pair_rij", &p.rij}, {"pair_normal", &p.normal}, {"pair_stretch", &p.stretch},
                        {"pair_tangential", &p.tangential}})
      putV(dg, n, *v);
    putD(dg, "pair_gap", p.gap);
    putI(dg, "pair_zoffset", p.zOffset);
    putI(dg, "pair_state", p.state);
    std::vector<int> kind;
    for (PairKind k : p.kind) kind.push_back(static_cast<int>(k));
    putI(dg, "pair_kind", kind);
    put(dg, "pair_factors", H5T_NATIVE_DOUBLE, p.factors.data(), p.factors.size(), 2);
    put(dg, "pair_resistance", H5T_NATIVE_DOUBLE, p.resistance.data(), p.resistance.size(), 16);
    putL(dg, "lookahead_steps", D.lookahead.steps);
    putV(dg, "lookahead_position", D.lookahead.x);
    putV(dg, "lookahead_drift", D.lookahead.drift);
    putS(dg, "lookahead_offset", D.lookahead.offset);
    putS(dg, "lookahead_strain", D.lookahead.strain);
    putS(dg, "skin_used_before", D.skinUsedBefore);
    H5Gclose(dg);
    const unsigned long long sum = tDigest;
    put(f, "checksum", H5T_NATIVE_ULLONG, &sum, 1, 1);
  } catch (...) {
    H5Fclose(f);
    std::remove(tmp.c_str());
    throw;
  }
  if (H5Fclose(f) < 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(tmp + ": cannot close the checkpoint (disk full?)");
  }
  const int fd = open(tmp.c_str(), O_RDONLY);
  if (fd >= 0) {
    fsync(fd);
    close(fd);
  }
  try {
    readCheckpoint(tmp);  // the read-back: its checksum must match what was written
  } catch (const InputError& e) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": the checkpoint read back is not what was written (disk full?): " + e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename the checkpoint");
}

Checkpoint readCheckpoint(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (access(path.c_str(), R_OK) != 0) throw InputError(path + ": no checkpoint to resume from");
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(path + ": not a readable checkpoint (truncated or corrupt)");
  Reader r{path};
  Checkpoint c;
  tDigest = 0;
  try {
    const long version = r.l(f, "format_version");
    if (version != kCheckpointVersion)
      throw InputError(path + ": checkpoint format version " + std::to_string(version) + "; this thicket reads version " +
                       std::to_string(kCheckpointVersion) + " only (continue the run with the thicket that wrote it, or start it again)");
    const auto scene = r.i(f, "scene");
    c.scene.assign(scene.begin(), scene.end());
    const hid_t lg = H5Gopen2(f, "loop", H5P_DEFAULT);
    const hid_t dg = H5Gopen2(f, "dynamics", H5P_DEFAULT);
    if (lg < 0 || dg < 0) throw InputError(path + ": truncated checkpoint (missing groups)");
    LoopState& L = c.loop;
    L.step = r.l(lg, "step");
    L.records = r.l(lg, "records");
    L.snapshots = r.l(lg, "snapshots");
    L.rigidityRecords = r.l(lg, "rigidity_records");
    L.strain0 = r.s(lg, "strain0");
    L.nextOut = r.s(lg, "next_out");
    L.nextSnapshot = r.s(lg, "next_snapshot");
    L.nextRigidity = r.s(lg, "next_rigidity");
    L.dispMax = r.s(lg, "disp_max");
    L.lastDt = r.s(lg, "last_dt");
    L.lastRecordStrain = r.s(lg, "last_record_strain");
    L.stiffnessAverage = r.s(lg, "stiffness_average");
    L.sceneDispMax = r.s(lg, "scene_disp_max");
    L.springDt = r.s(lg, "spring_dt");
    for (int k = 0; k < kHistorySeries; ++k) *historySeries(L.hist, k) = r.d(lg, kHistory[k]);
    DynamicsState& D = c.dyn;
    D.packing.dimension = static_cast<int>(r.l(dg, "dimension"));
    const auto box = r.d(dg, "box");
    if (box.size() != 4) throw InputError(path + ": bad box");
    D.packing.box = Box{box[0], box[1], box[2], box[3]};
    D.packing.strain = r.s(dg, "strain");
    D.time = r.s(dg, "time");
    D.strainSinceRebuild = r.s(dg, "strain_since_rebuild");
    D.kn = r.s(dg, "kn");
    D.kt = r.s(dg, "kt");
    D.rebuilds = r.l(dg, "rebuilds");
    D.analyses = r.l(dg, "analyses");
    D.packing.position = r.v3(dg, "position");
    D.packing.radius = r.d(dg, "radius");
    D.packing.label = r.i(dg, "label");
    D.drift = r.v3(dg, "drift");
    PairSet& p = D.pairs;
    p.list.first = r.i(dg, "pair_first");
    p.list.second = r.i(dg, "pair_second");
    p.rij = r.v3(dg, "pair_rij");
    p.normal = r.v3(dg, "pair_normal");
    p.stretch = r.v3(dg, "pair_stretch");
    p.tangential = r.v3(dg, "pair_tangential");
    p.gap = r.d(dg, "pair_gap");
    p.zOffset = r.i(dg, "pair_zoffset");
    p.state = r.i(dg, "pair_state");
    const auto kind = r.i(dg, "pair_kind");
    for (int k : kind) {
      if (k < 0 || k > 2) throw InputError(path + ": bad pair kind: the checkpoint is corrupt");
      p.kind.push_back(static_cast<PairKind>(k));
    }
    const std::size_t np = p.list.first.size();
    p.factors.resize(r.rows(dg, "pair_factors", 2));
    p.resistance.resize(r.rows(dg, "pair_resistance", 16));
    if (!p.factors.empty()) r.read(dg, "pair_factors", H5T_NATIVE_DOUBLE, p.factors.data());
    if (!p.resistance.empty()) r.read(dg, "pair_resistance", H5T_NATIVE_DOUBLE, p.resistance.data());
    D.lookahead.steps = r.l(dg, "lookahead_steps");
    D.lookahead.x = r.v3(dg, "lookahead_position");
    D.lookahead.drift = r.v3(dg, "lookahead_drift");
    D.lookahead.offset = r.s(dg, "lookahead_offset");
    D.lookahead.strain = r.s(dg, "lookahead_strain");
    D.skinUsedBefore = r.s(dg, "skin_used_before");
    H5Gclose(lg);
    H5Gclose(dg);
    {
      const std::uint64_t computed = tDigest;
      unsigned long long stored = 0;
      if (r.rows(f, "checksum", 1) != 1) throw InputError(path + ": 'checksum' is not a scalar");
      r.read(f, "checksum", H5T_NATIVE_ULLONG, &stored);
      if (stored != computed) throw InputError(path + ": checksum mismatch: the checkpoint is corrupt (truncated or overwritten)");
    }
    const std::size_t n = D.packing.radius.size();
    const bool consistent = D.packing.position.size() == n && D.drift.size() == n && p.list.second.size() == np &&
                            p.rij.size() == np && p.normal.size() == np && p.stretch.size() == np &&
                            p.tangential.size() == np && p.gap.size() == np && p.zOffset.size() == np &&
                            p.state.size() == np && p.kind.size() == np && p.factors.size() == np &&
                            p.resistance.size() == np && L.hist.time.size() == L.hist.strain.size() &&
                            D.lookahead.steps >= 0 &&
                            (D.lookahead.steps == 0 || (D.lookahead.x.size() == n && D.lookahead.drift.size() == n));
    bool indices = true;
    for (std::size_t k = 0; k < np && indices; ++k)
      indices = p.list.first[k] >= 0 && p.list.first[k] < p.list.second[k] && p.list.second[k] < static_cast<int>(n);
    if (!D.packing.label.empty()) {  // a permutation of 0 .. n-1
      std::vector<char> seen(n, 0);
      indices = indices && D.packing.label.size() == n;
      for (std::size_t k = 0; k < D.packing.label.size() && indices; ++k) {
        const int l = D.packing.label[k];
        indices = l >= 0 && l < static_cast<int>(n) && !seen[l];
        if (indices) seen[l] = 1;
      }
    }
    if (!consistent || !indices || n < 2) throw InputError(path + ": inconsistent array sizes: the checkpoint is corrupt");
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  return c;
}

}  // namespace thicket
