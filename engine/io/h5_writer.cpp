#include "engine/io/h5_writer.h"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "engine/files/atomic_file.h"
#include "engine/io/hdf5_handle.h"

namespace thicket {
namespace {

hid_t extendable(hid_t group, const char* name, hid_t type) {
  const hsize_t dims[1] = {0}, maxdims[1] = {H5S_UNLIMITED}, chunk[1] = {256};
  const H5Handle space = h5Space(H5Screate_simple(1, dims, maxdims));
  const H5Handle plist = h5Plist(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_chunk(plist, 1, chunk);
  const hid_t d = H5Dcreate2(group, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  if (d < 0) throw std::runtime_error(std::string("HDF5: cannot create dataset ") + name);
  return d;
}

void appendOne(hid_t d, hid_t type, const void* value, hsize_t index) {
  const hsize_t size[1] = {index + 1}, start[1] = {index}, count[1] = {1};
  H5Dset_extent(d, size);
  const H5Handle file = h5Space(H5Dget_space(d));
  H5Sselect_hyperslab(file, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const H5Handle mem = h5Space(H5Screate_simple(1, count, nullptr));
  if (H5Dwrite(d, type, mem, file, H5P_DEFAULT, value) < 0) throw std::runtime_error("HDF5: write failed (disk full?)");
}

void stringAttribute(hid_t obj, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.c_str());
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

void h5mdHeader(hid_t file, const std::string& version) {
  const hid_t h5md = H5Gcreate2(file, "h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const int ver[2] = {1, 1};
  const hsize_t two[1] = {2};
  const hid_t vs = H5Screate_simple(1, two, nullptr);
  const hid_t va = H5Acreate2(h5md, "version", H5T_NATIVE_INT, vs, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(va, H5T_NATIVE_INT, ver);
  H5Aclose(va);
  H5Sclose(vs);
  for (const char* g : {"author", "creator"}) {
    const hid_t gg = H5Gcreate2(h5md, g, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    stringAttribute(gg, "name", g[0] == 'a' ? "thicket user" : "thicket");
    if (g[0] == 'c') stringAttribute(gg, "version", version);
    H5Gclose(gg);
  }
  H5Gclose(h5md);
}

}  // namespace

namespace {
void textAttribute(hid_t obj, const char* name, const std::string& value);
}  // namespace

ObservableWriter::ObservableWriter(const std::string& path, const std::vector<SeriesInfo>& series,
                                   const std::string& scene, const std::string& version) {
  quietHdf5Errors();
  // SWMR (single writer, multiple readers) needs the latest file format; readers open the file with
  // h5py.File(path, "r", libver="latest", swmr=True) while the run goes on.
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (file_ < 0) throw std::runtime_error(path + ": cannot create the HDF5 file");
  h5mdHeader(file_, version);
  const hid_t params = H5Gcreate2(file_, "parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  stringAttribute(params, "scene", scene);
  H5Gclose(params);
  const hid_t obs = H5Gcreate2(file_, "observables", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const SeriesInfo& s : series) {
    const hid_t g = H5Gcreate2(obs, s.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    step_.push_back(extendable(g, "step", H5T_NATIVE_LLONG));
    time_.push_back(extendable(g, "time", H5T_NATIVE_DOUBLE));
    value_.push_back(extendable(g, "value", H5T_NATIVE_DOUBLE));
    textAttribute(value_.back(), "thicket_unit", s.unit);
    textAttribute(value_.back(), "description", s.description);
    textAttribute(time_.back(), "thicket_unit", "eta0/sigma0");
    H5Gclose(g);
  }
  H5Gclose(obs);
  if (H5Fstart_swmr_write(file_) < 0) throw std::runtime_error(path + ": cannot start SWMR writing");
  flush();
}

ObservableWriter::~ObservableWriter() {
  for (auto v : {&step_, &time_, &value_})
    for (auto d : *v) H5Dclose(d);
  if (file_ >= 0) H5Fclose(file_);
}

void ObservableWriter::append(long step, double time, const std::vector<double>& values) {
  const long long s = step;
  for (std::size_t k = 0; k < value_.size(); ++k) {
    appendOne(step_[k], H5T_NATIVE_LLONG, &s, records_);
    appendOne(time_[k], H5T_NATIVE_DOUBLE, &time, records_);
    appendOne(value_[k], H5T_NATIVE_DOUBLE, &values[k], records_);
  }
  ++records_;
}

std::unique_ptr<ObservableWriter> ObservableWriter::resume(const std::string& path, const std::vector<SeriesInfo>& series,
                                                           const std::string& scene, const std::string& version,
                                                           long records) {
  quietHdf5Errors();
  const H5Handle fapl = h5Plist(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  H5Handle old = h5File(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl));
  if (!old.valid()) throw std::runtime_error(path + ": cannot read the stream to resume");
  std::vector<long long> steps(records);
  std::vector<double> times(records);
  std::vector<std::vector<double>> values(series.size(), std::vector<double>(records));
  auto readFirst = [&](const std::string& name, hid_t type, void* out) {
    const H5Handle d = h5Dataset(H5Dopen2(old, name.c_str(), H5P_DEFAULT));
    const H5Handle fs = h5Space(d.valid() ? H5Dget_space(d) : -1);
    hsize_t n = 0;
    if (fs.valid()) H5Sget_simple_extent_dims(fs, &n, nullptr);
    if (!d.valid() || static_cast<long>(n) < records)
      throw std::runtime_error(path + ": " + name + " holds fewer records than the checkpoint");
    const hsize_t start[1] = {0}, count[1] = {static_cast<hsize_t>(records)};
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
    const H5Handle ms = h5Space(H5Screate_simple(1, count, nullptr));
    if (records > 0) H5Dread(d, type, ms, fs, H5P_DEFAULT, out);
  };
  readFirst("/observables/" + series[0].name + "/step", H5T_NATIVE_LLONG, steps.data());
  readFirst("/observables/" + series[0].name + "/time", H5T_NATIVE_DOUBLE, times.data());
  for (std::size_t k = 0; k < series.size(); ++k) {
    const std::string name = "/observables/" + series[k].name;
    if (k > 0 && H5Lexists(old, name.c_str(), H5P_DEFAULT) <= 0) {
      // a stream the thicket that started the run did not write: NaN for the records before the resume
      std::fill(values[k].begin(), values[k].end(), std::numeric_limits<double>::quiet_NaN());
      std::fprintf(stderr, "note: %s: '%s' was not streamed by the thicket that started this run: NaN before the resume\n",
                   path.c_str(), series[k].name.c_str());
      continue;
    }
    readFirst(name + "/value", H5T_NATIVE_DOUBLE, values[k].data());
  }
  old.close();
  auto w = std::make_unique<ObservableWriter>(path + ".resume", series, scene, version);
  std::vector<double> row(series.size());
  for (long r = 0; r < records; ++r) {
    for (std::size_t k = 0; k < series.size(); ++k) row[k] = values[k][r];
    w->append(static_cast<long>(steps[r]), times[r], row);
  }
  w->flush();
  if (std::rename((path + ".resume").c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot replace the stream");
  return w;
}

void ObservableWriter::flush() {
  for (auto v : {&step_, &time_, &value_})
    for (auto d : *v)
      if (H5Dflush(d) < 0) throw std::runtime_error("HDF5: flush failed (disk full?)");
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5: flush failed (disk full?)");
}

namespace {

// An extendable time series of frames of `cols` x `inner` doubles (inner = 1: scalars) with step and time.
struct Series {
  hid_t step, time, value;
};

Series createSeries(hid_t parent, const char* name, hsize_t cols, hsize_t inner) {
  const hid_t g = H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  Series s{extendable(g, "step", H5T_NATIVE_LLONG), extendable(g, "time", H5T_NATIVE_DOUBLE), -1};
  const int rank = inner > 1 ? 3 : 2;
  const hsize_t dims[3] = {0, cols, inner}, maxdims[3] = {H5S_UNLIMITED, cols, inner};
  const hsize_t chunk[3] = {1, cols, inner};
  const hid_t space = H5Screate_simple(rank, dims, maxdims);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, rank, chunk);
  s.value = H5Dcreate2(g, "value", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  H5Gclose(g);
  return s;
}

void appendFrame(const Series& s, long long step, double time, const double* data, hsize_t index) {
  appendOne(s.step, H5T_NATIVE_LLONG, &step, index);
  appendOne(s.time, H5T_NATIVE_DOUBLE, &time, index);
  hsize_t dims[3] = {0, 1, 1};
  const int rank = H5Sget_simple_extent_dims(h5Space(H5Dget_space(s.value)), dims, nullptr);
  dims[0] = index + 1;
  H5Dset_extent(s.value, dims);
  const H5Handle file = h5Space(H5Dget_space(s.value));
  hsize_t start[3] = {index, 0, 0}, count[3] = {1, dims[1], rank > 2 ? dims[2] : 1};
  H5Sselect_hyperslab(file, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const H5Handle mem = h5Space(H5Screate_simple(rank, count, nullptr));
  if (H5Dwrite(s.value, H5T_NATIVE_DOUBLE, mem, file, H5P_DEFAULT, data) < 0) throw std::runtime_error("HDF5: trajectory write failed (disk full?)");
}

void closeSeries(const Series& s) {
  H5Dclose(s.step);
  H5Dclose(s.time);
  H5Dclose(s.value);
}

template <class T>
void fixedDataset(hid_t parent, const char* name, hid_t type, const std::vector<T>& v, hsize_t inner = 1) {
  const hsize_t dims[2] = {v.size() / inner, inner};
  const hid_t space = H5Screate_simple(inner > 1 ? 2 : 1, dims, nullptr);
  const hid_t d = H5Dcreate2(parent, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (!v.empty()) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  H5Sclose(space);
}

void scalarAttribute(hid_t obj, const char* name, hid_t type, const void* value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value);
  H5Aclose(a);
  H5Sclose(space);
}


}  // namespace

namespace {

double monolayerThickness(const std::vector<double>& radius, int dimension) {
  return dimension == 2 && !radius.empty() ? 2 * *std::max_element(radius.begin(), radius.end()) : 0.0;
}

// A one-dimensional array of fixed-length strings (H5MD's box/boundary).
void stringArrayAttribute(hid_t obj, const char* name, const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size() + 1);
  std::vector<char> buffer(values.size() * width, '\0');
  for (std::size_t k = 0; k < values.size(); ++k) values[k].copy(buffer.data() + k * width, values[k].size());
  const H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, width);
  const hsize_t n = values.size();
  const H5Handle space = h5Space(H5Screate_simple(1, &n, nullptr));
  const H5Handle a = h5Attribute(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT));
  H5Awrite(a, type, buffer.data());
}

// A variable-length UTF-8 string attribute (what h5py and MDAnalysis read as a Python str).
void textAttribute(hid_t obj, const char* name, const std::string& value) {
  const H5Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const H5Handle space = h5Space(H5Screate(H5S_SCALAR));
  const H5Handle a = h5Attribute(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT));
  const char* text = value.c_str();
  H5Awrite(a, type, &text);
}

// H5MD unit attributes on a series: `unit` on value (if given) and time, `thicket_unit` saying what they are.
void seriesUnits(hid_t parent, const char* series, const char* unit, const char* thicketUnit) {
  const H5Handle g = h5Group(H5Gopen2(parent, series, H5P_DEFAULT));
  const H5Handle value = h5Dataset(H5Dopen2(g, "value", H5P_DEFAULT)), time = h5Dataset(H5Dopen2(g, "time", H5P_DEFAULT));
  if (unit) textAttribute(value, "unit", unit);
  textAttribute(value, "thicket_unit", thicketUnit);
  textAttribute(time, "unit", "ps");
  textAttribute(time, "thicket_unit", "t* = eta0/sigma0");
}

}  // namespace

TrajectoryWriter::TrajectoryWriter(const std::string& path, const std::vector<double>& radius,
                                   const std::string& version, int dimension)
    : n_(static_cast<int>(radius.size())), monolayer_(monolayerThickness(radius, dimension)) {
  quietHdf5Errors();
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw std::runtime_error(path + ": cannot create the HDF5 file");
  h5mdHeader(file_, version);
  const hid_t particles = H5Gcreate2(file_, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t traj = H5Gcreate2(particles, "trajectory", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  fixedDataset(traj, "radius", H5T_NATIVE_DOUBLE, radius);
  const hid_t box = H5Gcreate2(traj, "box", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const int three = 3;
  scalarAttribute(box, "dimension", H5T_NATIVE_INT, &three);
  scalarAttribute(box, "thicket_dimension", H5T_NATIVE_INT, &dimension);
  stringArrayAttribute(box, "boundary", {"periodic", dimension == 2 ? "none" : "periodic", "periodic"});
  stringAttribute(box, "lees_edwards",
                  "sheared along x with the gradient along z: the image across z is shifted along x by "
                  "lees_edwards_offset (the edges are those of the unsheared box)");
  for (auto s : {createSeries(box, "edges", 3, 3), createSeries(box, "lees_edwards_offset", 1, 1),
                 createSeries(box, "strain", 1, 1)})
    closeSeries(s);
  seriesUnits(box, "edges", "Angstrom", dimension == 2 ? "a (y: the monolayer's thickness, twice the largest radius)" : "a");
  seriesUnits(box, "lees_edwards_offset", "Angstrom", "a");
  seriesUnits(box, "strain", nullptr, "dimensionless");
  H5Gclose(box);
  for (const char* name : {"position", "velocity", "angular_velocity"}) closeSeries(createSeries(traj, name, n_, 3));
  seriesUnits(traj, "position", "Angstrom", "a (the small radius)");
  seriesUnits(traj, "velocity", "Angstrom ps-1", "a/t*");
  seriesUnits(traj, "angular_velocity", "ps-1", "1/t*");
  {
    const H5Handle r = h5Dataset(H5Dopen2(traj, "radius", H5P_DEFAULT));
    textAttribute(r, "unit", "Angstrom");
    textAttribute(r, "thicket_unit", "a");
  }
  H5Gclose(traj);
  H5Gclose(particles);
  const hid_t contacts = H5Gcreate2(file_, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Gclose(contacts);
  H5Fflush(file_, H5F_SCOPE_GLOBAL);
}

std::unique_ptr<TrajectoryWriter> TrajectoryWriter::resume(const std::string& path, const std::vector<double>& radius,
                                                           const std::string& version, int dimension, long snapshots) {
  quietHdf5Errors();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  bool ok = f >= 0;
  if (ok) {
    for (const char* p : {"particles/trajectory/box/edges", "particles/trajectory/box/lees_edwards_offset",
                          "particles/trajectory/box/strain", "particles/trajectory/position",
                          "particles/trajectory/velocity", "particles/trajectory/angular_velocity"}) {
      const hid_t g = H5Gopen2(f, p, H5P_DEFAULT);
      if (g < 0) { ok = false; break; }
      for (const char* name : {"step", "time", "value"}) {
        const hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
        hsize_t dims[3] = {0, 0, 0};
        const hid_t s = H5Dget_space(d);
        H5Sget_simple_extent_dims(s, dims, nullptr);
        H5Sclose(s);
        ok = ok && d >= 0 && static_cast<long>(dims[0]) >= snapshots;
        dims[0] = snapshots;
        if (ok) H5Dset_extent(d, dims);
        if (d >= 0) H5Dclose(d);
      }
      H5Gclose(g);
    }
    for (long k = snapshots; ok; ++k) {  // contact snapshots written after the checkpoint
      char name[32];
      std::snprintf(name, sizeof name, "contacts/%06ld", k);
      if (H5Lexists(f, name, H5P_DEFAULT) <= 0) break;
      H5Ldelete(f, name, H5P_DEFAULT);
    }
  }
  if (!ok) {
    if (f >= 0) H5Fclose(f);
    std::rename(path.c_str(), (path + ".broken").c_str());
    std::fprintf(stderr, "warning: %s could not be continued; moved to %s.broken, starting a new one\n", path.c_str(),
                 path.c_str());
    return std::make_unique<TrajectoryWriter>(path, radius, version, dimension);
  }
  std::unique_ptr<TrajectoryWriter> w(new TrajectoryWriter());
  w->file_ = f;
  w->n_ = static_cast<int>(radius.size());
  w->monolayer_ = monolayerThickness(radius, dimension);
  w->snapshots_ = snapshots;
  return w;
}

TrajectoryWriter::~TrajectoryWriter() {
  if (file_ >= 0) H5Fclose(file_);
}

void TrajectoryWriter::append(long step, double time, double strain, const double box[3], double offset,
                              const std::vector<double>& x, const std::vector<double>& v,
                              const std::vector<double>& w, const ContactSnapshot& c) {
  auto series = [&](const char* path) {
    const hid_t g = H5Gopen2(file_, path, H5P_DEFAULT);
    Series s{H5Dopen2(g, "step", H5P_DEFAULT), H5Dopen2(g, "time", H5P_DEFAULT), H5Dopen2(g, "value", H5P_DEFAULT)};
    H5Gclose(g);
    return s;
  };
  const double edges[9] = {box[0], 0, 0, 0, monolayer_ > 0 ? monolayer_ : box[1], 0, 0, 0, box[2]};
  const std::pair<const char*, const double*> frames[] = {
      {"particles/trajectory/box/edges", edges},
      {"particles/trajectory/box/lees_edwards_offset", &offset},
      {"particles/trajectory/box/strain", &strain},
      {"particles/trajectory/position", x.data()},
      {"particles/trajectory/velocity", v.data()},
      {"particles/trajectory/angular_velocity", w.data()}};
  for (const auto& [path, data] : frames) {
    const Series s = series(path);
    appendFrame(s, step, time, data, snapshots_);
    closeSeries(s);
  }
  char name[32];
  std::snprintf(name, sizeof name, "contacts/%06ld", snapshots_);
  const hid_t g = H5Gcreate2(file_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const long long st = step;
  scalarAttribute(g, "step", H5T_NATIVE_LLONG, &st);
  scalarAttribute(g, "time", H5T_NATIVE_DOUBLE, &time);
  scalarAttribute(g, "strain", H5T_NATIVE_DOUBLE, &strain);
  fixedDataset(g, "i", H5T_NATIVE_INT, c.i);
  fixedDataset(g, "j", H5T_NATIVE_INT, c.j);
  fixedDataset(g, "state", H5T_NATIVE_INT, c.state);
  fixedDataset(g, "normal_force", H5T_NATIVE_DOUBLE, c.normalForce);
  fixedDataset(g, "tangential_force", H5T_NATIVE_DOUBLE, c.tangentialForce, 3);
  fixedDataset(g, "gap", H5T_NATIVE_DOUBLE, c.gap);
  H5Gclose(g);
  ++snapshots_;
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5: flush failed (disk full?)");
}

void hdf5NoCleanupAtExit() { H5dont_atexit(); }

std::string hdf5Version() {
  unsigned maj, min, rel;
  H5get_libversion(&maj, &min, &rel);
  return "HDF5 " + std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel);
}

}  // namespace thicket

namespace thicket {

void writeLandscapes(const std::string& path, const std::vector<double>& alpha, const std::vector<double>& beta,
                     const std::vector<double>& mus, const std::vector<std::vector<double>>& losses) {
  quietHdf5Errors();
  replaceAtomically(path, [&](const std::string& tmp) {
    H5Handle f = h5File(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!f.valid()) throw std::runtime_error(tmp + ": cannot create");
    auto write = [&](hid_t parent, const char* name, const std::vector<double>& v, hsize_t rows, hsize_t cols) {
      const hsize_t dims[2] = {rows, cols};
      const H5Handle s = h5Space(H5Screate_simple(cols > 1 ? 2 : 1, dims, nullptr));
      const H5Handle d = h5Dataset(H5Dcreate2(parent, name, H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      return d.valid() && H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0;
    };
    bool ok = write(f, "alpha", alpha, alpha.size(), 1) && write(f, "beta", beta, beta.size(), 1);
    for (size_t k = 0; ok && k < mus.size(); ++k) {
      const std::string name = "mu_" + std::to_string(k);
      const H5Handle g = h5Group(H5Gcreate2(f, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      const H5Handle s = h5Space(H5Screate(H5S_SCALAR));
      const H5Handle a = h5Attribute(H5Acreate2(g, "mu", H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, H5P_DEFAULT));
      ok = a.valid() && H5Awrite(a, H5T_NATIVE_DOUBLE, &mus[k]) >= 0 && write(g, "loss", losses[k], alpha.size(), beta.size());
    }
    if (f.close() < 0 || !ok) throw std::runtime_error(tmp + ": cannot write (disk full?)");
  });
}

}  // namespace thicket
