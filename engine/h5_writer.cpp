#include "engine/h5_writer.h"

#include <hdf5.h>

#include <stdexcept>

namespace thicket {
namespace {

hid_t extendable(hid_t group, const char* name, hid_t type) {
  const hsize_t dims[1] = {0}, maxdims[1] = {H5S_UNLIMITED}, chunk[1] = {256};
  const hid_t space = H5Screate_simple(1, dims, maxdims);
  const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(plist, 1, chunk);
  const hid_t d = H5Dcreate2(group, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
  H5Pclose(plist);
  H5Sclose(space);
  if (d < 0) throw std::runtime_error(std::string("HDF5: cannot create dataset ") + name);
  return d;
}

void appendOne(hid_t d, hid_t type, const void* value, hsize_t index) {
  const hsize_t size[1] = {index + 1}, start[1] = {index}, count[1] = {1};
  H5Dset_extent(d, size);
  const hid_t file = H5Dget_space(d);
  H5Sselect_hyperslab(file, H5S_SELECT_SET, start, nullptr, count, nullptr);
  const hid_t mem = H5Screate_simple(1, count, nullptr);
  const herr_t st = H5Dwrite(d, type, mem, file, H5P_DEFAULT, value);
  H5Sclose(mem);
  H5Sclose(file);
  if (st < 0) throw std::runtime_error("HDF5: write failed (disk full?)");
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

}  // namespace

ObservableWriter::ObservableWriter(const std::string& path, const std::vector<std::string>& names,
                                   const std::string& scene, const std::string& version) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  // SWMR (single writer, multiple readers) needs the latest file format; readers open the file with
  // h5py.File(path, "r", libver="latest", swmr=True) while the run goes on.
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (file_ < 0) throw std::runtime_error(path + ": cannot create the HDF5 file");
  const hid_t h5md = H5Gcreate2(file_, "h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const int ver[2] = {1, 1};
  const hsize_t two[1] = {2};
  const hid_t vs = H5Screate_simple(1, two, nullptr);
  const hid_t va = H5Acreate2(h5md, "version", H5T_NATIVE_INT, vs, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(va, H5T_NATIVE_INT, ver);
  H5Aclose(va);
  H5Sclose(vs);
  const hid_t author = H5Gcreate2(h5md, "author", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  stringAttribute(author, "name", "thicket user");
  H5Gclose(author);
  const hid_t creator = H5Gcreate2(h5md, "creator", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  stringAttribute(creator, "name", "thicket");
  stringAttribute(creator, "version", version);
  H5Gclose(creator);
  H5Gclose(h5md);
  const hid_t params = H5Gcreate2(file_, "parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  stringAttribute(params, "scene", scene);
  H5Gclose(params);
  const hid_t obs = H5Gcreate2(file_, "observables", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const auto& n : names) {
    const hid_t g = H5Gcreate2(obs, n.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    step_.push_back(extendable(g, "step", H5T_NATIVE_LLONG));
    time_.push_back(extendable(g, "time", H5T_NATIVE_DOUBLE));
    value_.push_back(extendable(g, "value", H5T_NATIVE_DOUBLE));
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

void ObservableWriter::flush() {
  for (auto v : {&step_, &time_, &value_})
    for (auto d : *v)
      if (H5Dflush(d) < 0) throw std::runtime_error("HDF5: flush failed (disk full?)");
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0) throw std::runtime_error("HDF5: flush failed (disk full?)");
}

std::string hdf5Version() {
  unsigned maj, min, rel;
  H5get_libversion(&maj, &min, &rel);
  return "HDF5 " + std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel);
}

}  // namespace thicket
