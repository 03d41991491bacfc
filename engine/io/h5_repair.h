// Files a killed writer left open. A run writes rheo.h5 and rigidity.h5 as a SWMR (single writer, multiple
// readers) writer; killed with SIGKILL (out of memory, a lost node), it leaves the superblock marked "open
// for writing", and every reader but a SWMR one refuses the file (h5py's defaults, h5dump, HDFView). The
// records flushed before the kill are all there: clearing the mark, as `h5clear -s` does, makes the file an
// ordinary one again. traj.h5 and checkpoint.h5 are not written that way and need nothing.
#pragma once
#include <string>
#include <vector>

namespace thicket {

enum class Hdf5FileState { kClean, kRepaired, kMissing };

// Opens path as an ordinary reader would; if the file is marked open by a writer, clears the mark (or, with an
// HDF5 that does not allow that, rewrites the file from a SWMR read). Throws InputError if the file is not a
// readable HDF5 file either way.
Hdf5FileState repairHdf5File(const std::string& path);

struct RepairedFile {
  std::string name;  // rheo.h5, rigidity.h5, traj.h5
  Hdf5FileState state;
};

// Every HDF5 stream of a run directory. Throws InputError when a live run holds the directory (its files are
// left alone) or when a file cannot be made readable.
std::vector<RepairedFile> repairRunDirectory(const std::string& dir);

// repairRunDirectory for the commands that open a run directory on their way: it says on stderr what it
// repaired, leaves a directory a live run holds alone, and returns false then.
bool repairOnTheWay(const std::string& dir, const char* command);

}  // namespace thicket
