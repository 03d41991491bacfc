#include "engine/io/checkpoint.h"

#include <unistd.h>

#include <cstdint>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "engine/core/errors.h"
#include "engine/files/atomic_file.h"
#include "engine/io/hdf5_handle.h"

namespace thicket {
namespace {

// A checksum over every dataset (FNV-1a of name and bytes, summed over datasets so that the order does not
// matter). The writer reads the file back and compares: HDF5 has been seen to close a file on a full disk
// without an error and with zeros in place of data, and a resume must never read such a file.
std::uint64_t digestOf(const char* name, const void* data, std::size_t bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char* c = name; *c; ++c) h = (h ^ static_cast<unsigned char>(*c)) * 1099511628211ull;
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t k = 0; k < bytes; ++k) h = (h ^ b[k]) * 1099511628211ull;
  return h;
}

// The one field table of checkpoint.h5: every dataset, its group ("" the root) and its member, for the
// writer (C = const CheckpointFile) and the reader (C = CheckpointFile) alike. Io provides integer, real,
// reals, ints, vectors, rows (an array of structs of doubles, `cols` per element), kinds and text.
template <class Io, class C>
void fields(Io& io, C& c) {
  io.text("", "scene", c.scene);
  for (auto& e : c.loop.entries) {
    if (e.kind == LoopRecord::Kind::kInteger) io.integer("loop", e.name.c_str(), e.integer);
    else if (e.kind == LoopRecord::Kind::kReal) io.real("loop", e.name.c_str(), e.real);
    else io.reals("loop", e.name.c_str(), e.series);
  }
  auto& D = c.dyn;
  io.integer("dynamics", "dimension", D.packing.dimension);
  io.box("dynamics", "box", D.packing.box);
  io.real("dynamics", "strain", D.packing.strain);
  io.real("dynamics", "time", D.time);
  io.real("dynamics", "strain_since_rebuild", D.strainSinceRebuild);
  io.real("dynamics", "kn", D.kn);
  io.real("dynamics", "kt", D.kt);
  io.integer("dynamics", "rebuilds", D.rebuilds);
  io.integer("dynamics", "analyses", D.analyses);
  io.vectors("dynamics", "position", D.packing.position);
  io.reals("dynamics", "radius", D.packing.radius);
  io.ints("dynamics", "label", D.packing.label);  // input index of each particle (run.particle_order)
  io.vectors("dynamics", "drift", D.drift);
  auto& p = D.pairs;
  io.ints("dynamics", "pair_first", p.list.first);
  io.ints("dynamics", "pair_second", p.list.second);
  io.vectors("dynamics", "pair_rij", p.rij);
  io.vectors("dynamics", "pair_normal", p.normal);
  io.vectors("dynamics", "pair_stretch", p.stretch);
  io.vectors("dynamics", "pair_tangential", p.tangential);
  io.optionalVectors("dynamics", "pair_rolling_stretch", p.rollingStretch);  // empty without rolling friction
  io.optionalInts("dynamics", "pair_rolling_state", p.rollingState);
  io.reals("dynamics", "pair_gap", p.gap);
  io.ints("dynamics", "pair_zoffset", p.zOffset);
  io.ints("dynamics", "pair_state", p.state);
  io.kinds("dynamics", "pair_kind", p.kind);
  io.rows("dynamics", "pair_factors", p.factors, 2);
  io.rows("dynamics", "pair_resistance", p.resistance, 16);
  // the next pair list on its way: a resumed run builds the same list again
  io.integer("dynamics", "lookahead_steps", D.lookahead.steps);
  io.vectors("dynamics", "lookahead_position", D.lookahead.x);
  io.vectors("dynamics", "lookahead_drift", D.lookahead.drift);
  io.real("dynamics", "lookahead_offset", D.lookahead.offset);
  io.real("dynamics", "lookahead_strain", D.lookahead.strain);
  io.reals("dynamics", "last_solution", D.solution);  // the warm start of the next iterative solve
}

// The groups of the file opened so far ("" is the file itself); open() makes the handle of a new one.
class GroupCache {
 public:
  template <class Open>
  hid_t get(hid_t file, const std::string& g, const Open& open) {
    if (g.empty()) return file;
    auto it = groups_.find(g);
    if (it == groups_.end()) it = groups_.emplace(g, open()).first;
    return it->second;
  }

 private:
  std::map<std::string, H5Handle> groups_;
};

class Writer {
 public:
  explicit Writer(hid_t file) : file_(file) {}
  std::uint64_t digest = 0;

  template <class T>
  void integer(const char* g, const char* n, const T& v) {
    const long long x = v;
    put(g, n, H5T_NATIVE_LLONG, &x, 1, 1);
  }
  void real(const char* g, const char* n, double v) { put(g, n, H5T_NATIVE_DOUBLE, &v, 1, 1); }
  void reals(const char* g, const char* n, const std::vector<double>& v) { put(g, n, H5T_NATIVE_DOUBLE, v.data(), v.size(), 1); }
  void ints(const char* g, const char* n, const std::vector<int>& v) { put(g, n, H5T_NATIVE_INT, v.data(), v.size(), 1); }
  void vectors(const char* g, const char* n, const std::vector<Vec3>& v) {
    put(g, n, H5T_NATIVE_DOUBLE, v.empty() ? nullptr : v[0].data(), v.size(), 3);
  }
  // a field only some models have, written always (empty: it digests nothing, as in files without it)
  void optionalVectors(const char* g, const char* n, const std::vector<Vec3>& v) { vectors(g, n, v); }
  void optionalInts(const char* g, const char* n, const std::vector<int>& v) { ints(g, n, v); }
  template <class T>
  void rows(const char* g, const char* n, const std::vector<T>& v, hsize_t cols) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (sizeof(T) != cols * sizeof(double)) throw std::logic_error(std::string("checkpoint: ") + n + " is not " + std::to_string(cols) + " doubles");
    put(g, n, H5T_NATIVE_DOUBLE, v.data(), v.size(), cols);
  }
  void kinds(const char* g, const char* n, const std::vector<PairKind>& v) {
    std::vector<int> k;
    for (PairKind x : v) k.push_back(static_cast<int>(x));
    ints(g, n, k);
  }
  void box(const char* g, const char* n, const Box& b) { reals(g, n, {b.lx, b.ly, b.lz, b.offset}); }
  void text(const char* g, const char* n, const std::string& s) { ints(g, n, std::vector<int>(s.begin(), s.end())); }

  void put(const char* g, const char* name, hid_t type, const void* data, hsize_t rows, hsize_t cols) {
    const hsize_t dims[2] = {rows, cols};
    const H5Handle space = h5Space(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr));
    const H5Handle d = h5Dataset(H5Dcreate2(group(g), name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    const herr_t st = (d.valid() && rows > 0) ? H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
    if (!d.valid() || st < 0) throw std::runtime_error(std::string("checkpoint: cannot write ") + name + " (disk full?)");
    if (rows > 0) digest += digestOf(name, data, rows * cols * H5Tget_size(type));
  }

 private:
  hid_t group(const std::string& g) {
    return groups_.get(file_, g, [&] {
      H5Handle h = h5Group(H5Gcreate2(file_, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      if (!h.valid()) throw std::runtime_error("checkpoint: cannot create group " + g + " (disk full?)");
      return h;
    });
  }
  hid_t file_;
  GroupCache groups_;
};

class Reader {
 public:
  Reader(hid_t file, std::string path) : file_(file), path_(std::move(path)) {}
  std::uint64_t digest = 0;

  template <class T>
  void integer(const char* g, const char* n, T& v) {
    if (rowsOf(g, n, 1) != 1) throw InputError(path_ + ": '" + n + "' is not a scalar");
    long long x = 0;
    read(g, n, H5T_NATIVE_LLONG, &x);
    v = static_cast<T>(x);
  }
  void real(const char* g, const char* n, double& v) {
    std::vector<double> x;
    reals(g, n, x);
    if (x.size() != 1) throw InputError(path_ + ": '" + n + "' is not a scalar");
    v = x[0];
  }
  void reals(const char* g, const char* n, std::vector<double>& v) { array(g, n, v, H5T_NATIVE_DOUBLE); }
  void ints(const char* g, const char* n, std::vector<int>& v) { array(g, n, v, H5T_NATIVE_INT); }
  void vectors(const char* g, const char* n, std::vector<Vec3>& v) {
    v.resize(rowsOf(g, n, 3));
    if (!v.empty()) read(g, n, H5T_NATIVE_DOUBLE, v[0].data());
  }
  // absent in a checkpoint written before the field existed: empty, as that run had it
  void optionalVectors(const char* g, const char* n, std::vector<Vec3>& v) {
    v.clear();
    if (has(g, n)) vectors(g, n, v);
  }
  void optionalInts(const char* g, const char* n, std::vector<int>& v) {
    v.clear();
    if (has(g, n)) ints(g, n, v);
  }
  bool has(const char* g, const char* n) { return H5Lexists(group(g), n, H5P_DEFAULT) > 0; }
  template <class T>
  void rows(const char* g, const char* n, std::vector<T>& v, hsize_t cols) {
    v.resize(rowsOf(g, n, cols));
    if (!v.empty()) read(g, n, H5T_NATIVE_DOUBLE, v.data());
  }
  void kinds(const char* g, const char* n, std::vector<PairKind>& v) {
    std::vector<int> k;
    ints(g, n, k);
    v.clear();
    for (int x : k) {
      if (x < 0 || x > 2) throw InputError(path_ + ": bad pair kind: the checkpoint is corrupt");
      v.push_back(static_cast<PairKind>(x));
    }
  }
  void box(const char* g, const char* n, Box& b) {
    std::vector<double> x;
    reals(g, n, x);
    if (x.size() != 4) throw InputError(path_ + ": bad box");
    b = Box{x[0], x[1], x[2], x[3]};
  }
  void text(const char* g, const char* n, std::string& s) {
    std::vector<int> x;
    ints(g, n, x);
    s.assign(x.begin(), x.end());
  }

  hsize_t rowsOf(const char* g, const char* name, hsize_t cols) {
    const H5Handle d = h5Dataset(H5Dopen2(group(g), name, H5P_DEFAULT));
    if (!d.valid()) throw InputError(path_ + ": missing '" + name + "': truncated or not a thicket checkpoint");
    const H5Handle s = h5Space(H5Dget_space(d));
    hsize_t dims[2] = {0, 1};
    const int rank = H5Sget_simple_extent_dims(s, dims, nullptr);
    if ((cols > 1) != (rank == 2) || (rank == 2 && dims[1] != cols))
      throw InputError(path_ + ": '" + name + "' has the wrong shape");
    return dims[0];
  }
  void read(const char* g, const char* name, hid_t type, void* out) {
    const H5Handle d = h5Dataset(H5Dopen2(group(g), name, H5P_DEFAULT));
    const H5Handle space = h5Space(H5Dget_space(d));
    const hssize_t points = H5Sget_simple_extent_npoints(space);
    const herr_t st = H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out);
    if (st < 0 || points < 0) throw InputError(path_ + ": cannot read '" + name + "': the checkpoint is corrupt");
    digest += digestOf(name, out, static_cast<std::size_t>(points) * H5Tget_size(type));
  }

 private:
  template <class T>
  void array(const char* g, const char* n, std::vector<T>& v, hid_t type) {
    v.resize(rowsOf(g, n, 1));
    if (!v.empty()) read(g, n, type, v.data());
  }
  hid_t group(const std::string& g) {
    return groups_.get(file_, g, [&] {
      H5Handle h = h5Group(H5Gopen2(file_, g.c_str(), H5P_DEFAULT));
      if (!h.valid()) throw InputError(path_ + ": truncated checkpoint (missing group " + g + ")");
      return h;
    });
  }
  hid_t file_;
  std::string path_;
  GroupCache groups_;
};

// Sizes and indices that agree with each other: a checkpoint that passes its checksum but not this was
// written by another program or corrupted before the checksum was taken.
void checkConsistent(const CheckpointFile& c, const std::string& path) {
  const DynamicsState& D = c.dyn;
  const PairSet& p = D.pairs;
  const std::size_t n = D.packing.radius.size(), np = p.list.first.size();
  const bool sizes = D.packing.position.size() == n && D.drift.size() == n && p.list.second.size() == np &&
                     p.rij.size() == np && p.normal.size() == np && p.stretch.size() == np &&
                     p.tangential.size() == np && p.gap.size() == np && p.zOffset.size() == np &&
                     p.state.size() == np && p.kind.size() == np && p.factors.size() == np &&
                     p.resistance.size() == np && (p.rollingStretch.empty() || p.rollingStretch.size() == np) &&
                     p.rollingState.size() == p.rollingStretch.size() && D.lookahead.steps >= 0 && (D.solution.empty() || (n > 0 && D.solution.size() % (2 * n) == 0)) &&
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
  if (!sizes || !indices || n < 2) throw InputError(path + ": inconsistent array sizes: the checkpoint is corrupt");
}

}  // namespace

void writeCheckpointFile(const std::string& path, const CheckpointFile& c) {
  quietHdf5Errors();
  replaceAtomically(path, [&](const std::string& tmp) {
    {
      H5Handle f = h5File(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
      if (!f.valid()) throw std::runtime_error(tmp + ": cannot create the checkpoint");
      Writer w(f);
      w.integer("", "format_version", kCheckpointVersion);
      fields(w, c);
      const unsigned long long sum = w.digest;
      w.put("", "checksum", H5T_NATIVE_ULLONG, &sum, 1, 1);
      if (f.close() < 0) throw std::runtime_error(tmp + ": cannot close the checkpoint (disk full?)");
    }
    try {
      readCheckpointFile(tmp, c.loop);  // the read-back: its checksum must match what was written
    } catch (const InputError& e) {
      throw std::runtime_error(path + ": the checkpoint read back is not what was written (disk full?): " + e.what());
    }
  });
}

CheckpointFile readCheckpointFile(const std::string& path, const LoopRecord& loop) {
  quietHdf5Errors();
  if (access(path.c_str(), R_OK) != 0) throw InputError(path + ": no checkpoint to resume from");
  const H5Handle f = h5File(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) throw InputError(path + ": not a readable checkpoint (truncated or corrupt)");
  Reader r(f, path);
  long version = 0;
  r.integer("", "format_version", version);
  if (version != kCheckpointVersion)
    throw InputError(path + ": checkpoint format version " + std::to_string(version) + "; this thicket reads version " +
                     std::to_string(kCheckpointVersion) + " only (continue the run with the thicket that wrote it, or start it again)");
  CheckpointFile c;
  c.loop = loop;
  fields(r, c);
  const std::uint64_t computed = r.digest;
  unsigned long long stored = 0;
  if (r.rowsOf("", "checksum", 1) != 1) throw InputError(path + ": 'checksum' is not a scalar");
  r.read("", "checksum", H5T_NATIVE_ULLONG, &stored);
  if (stored != computed) throw InputError(path + ": checksum mismatch: the checkpoint is corrupt (truncated or overwritten)");
  checkConsistent(c, path);
  return c;
}

}  // namespace thicket
