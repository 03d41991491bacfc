#include "engine/io/h5_repair.h"

#include <hdf5.h>
#include <unistd.h>

#include <cstdio>

#include "engine/core/errors.h"
#include "engine/files/atomic_file.h"
#include "engine/io/hdf5_handle.h"
#include "engine/files/run_lock.h"

namespace thicket {
namespace {

bool opensPlainly(const std::string& path) {
  const H5Handle f = h5File(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  return f.valid();
}

// h5clear -s: the library's own "clear the status flags" file-access property, then an ordinary close.
bool clearStatusFlags(const std::string& path) {
  const H5Handle fapl = h5Plist(H5Pcreate(H5P_FILE_ACCESS));
  hbool_t clear = 1;
  if (H5Pexist(fapl, "clear_status_flags") <= 0 || H5Pset(fapl, "clear_status_flags", &clear) < 0) return false;
  H5Handle f = h5File(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl));
  return f.valid() && f.close() >= 0;
}

// The fallback: every object of the file as a SWMR reader sees it, copied into a new file that replaces it.
bool rewriteFromSwmrRead(const std::string& path) {
  const H5Handle src = h5File(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT));
  if (!src.valid()) return false;
  bool ok = true;
  replaceAtomically(path, [&](const std::string& tmp) {
    H5Handle dst = h5File(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!dst.valid()) throw InputError(tmp + ": cannot create");
    struct Copy {
      hid_t dst;
      bool ok;
    } c{dst, true};
    H5Literate(src, H5_INDEX_NAME, H5_ITER_INC, nullptr,
                [](hid_t group, const char* name, const H5L_info_t*, void* data) -> herr_t {
                  auto* c = static_cast<Copy*>(data);
                  if (H5Ocopy(group, name, c->dst, name, H5P_DEFAULT, H5P_DEFAULT) < 0) c->ok = false;
                  return 0;
                },
                &c);
    ok = c.ok && dst.close() >= 0;
    if (!ok) throw InputError(path + ": cannot copy its contents");
  });
  return ok;
}

}  // namespace

Hdf5FileState repairHdf5File(const std::string& path) {
  quietHdf5Errors();
  if (access(path.c_str(), F_OK) != 0) return Hdf5FileState::kMissing;
  if (opensPlainly(path)) return Hdf5FileState::kClean;
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw InputError(path + ": not an HDF5 file (truncated or overwritten)");
  if ((clearStatusFlags(path) || rewriteFromSwmrRead(path)) && opensPlainly(path)) return Hdf5FileState::kRepaired;
  throw InputError(path + ": left open by a writer and could not be repaired");
}

std::vector<RepairedFile> repairRunDirectory(const std::string& dir) {
  if (access(dir.c_str(), F_OK) != 0) throw InputError(dir + ": no such run directory");
  if (access((dir + "/rheo.h5").c_str(), F_OK) != 0 && access((dir + "/scene.resolved.toml").c_str(), F_OK) != 0)
    throw InputError(dir + ": not a thicket run directory (no rheo.h5 or scene.resolved.toml)");
  if (RunLock::heldElsewhere(dir))
    throw InputError(dir + ": a run is writing here now; its files are left alone until it ends");
  std::vector<RepairedFile> out;
  for (const char* name : {"rheo.h5", "rigidity.h5", "traj.h5"}) out.push_back({name, repairHdf5File(dir + "/" + name)});
  return out;
}

bool repairOnTheWay(const std::string& dir, const char* command) {
  if (RunLock::heldElsewhere(dir)) return false;
  for (const RepairedFile& f : repairRunDirectory(dir))
    if (f.state == Hdf5FileState::kRepaired)
      std::fprintf(stderr, "%s: %s/%s was left open by a killed run; repaired (its flushed records kept)\n", command,
                   dir.c_str(), f.name.c_str());
  return true;
}

}  // namespace thicket
