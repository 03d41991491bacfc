// HDF5 handles with an owner: an H5Handle closes its id (with the library's close function for its kind)
// when it goes out of scope, a throw included. Private to io/, the HDF5 doorway.
#pragma once
#include <hdf5.h>

#include <utility>

namespace thicket {

class H5Handle {
 public:
  using Close = herr_t (*)(hid_t);
  H5Handle() = default;
  H5Handle(hid_t id, Close close) : id_(id), close_(close) {}
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  H5Handle& operator=(H5Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      close_ = o.close_;
    }
    return *this;
  }
  ~H5Handle() { reset(); }

  hid_t id() const { return id_; }
  operator hid_t() const { return id_; }  // NOLINT: passed straight to the library's calls
  bool valid() const { return id_ >= 0; }
  // Closes now; the library's status (negative: the close failed, e.g. a full disk on a file).
  herr_t close() {
    const herr_t s = id_ >= 0 && close_ ? close_(id_) : 0;
    id_ = -1;
    return s;
  }

 private:
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t id_ = -1;
  Close close_ = nullptr;
};

inline H5Handle h5File(hid_t id) { return {id, H5Fclose}; }
inline H5Handle h5Group(hid_t id) { return {id, H5Gclose}; }
inline H5Handle h5Dataset(hid_t id) { return {id, H5Dclose}; }
inline H5Handle h5Space(hid_t id) { return {id, H5Sclose}; }
inline H5Handle h5Attribute(hid_t id) { return {id, H5Aclose}; }
inline H5Handle h5Plist(hid_t id) { return {id, H5Pclose}; }

// The library's automatic error printing off, once per process: every failure here is reported by the
// caller, with the file's name, as an exception.
inline void quietHdf5Errors() {
  static const bool quiet = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)quiet;
}

}  // namespace thicket
