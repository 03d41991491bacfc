// The doorway to HDF5: rheo.h5 in the H5MD layout, /observables/<name>/{step,time,value} appended record by
// record and flushed, so a reader sees complete records and a killed run leaves a readable file.
#pragma once
#include <memory>
#include <string>
#include <vector>

namespace thicket {

// One observable's series: its name under /observables and what its value attributes say.
struct SeriesInfo {
  std::string name, unit, description;
};

class ObservableWriter {
 public:
  // Creates (truncates) the file with /h5md, /parameters (the resolved scene) and one group per observable.
  ObservableWriter(const std::string& path, const std::vector<SeriesInfo>& series, const std::string& resolvedScene,
                   const std::string& creatorVersion);
  ~ObservableWriter();
  ObservableWriter(const ObservableWriter&) = delete;
  ObservableWriter& operator=(const ObservableWriter&) = delete;

  // Resuming: rewrites the file with its first `records` records (read as a SWMR reader, so a file left by a
  // killed run works too), then appends as usual.
  static std::unique_ptr<ObservableWriter> resume(const std::string& path, const std::vector<SeriesInfo>& series,
                                                  const std::string& resolvedScene, const std::string& creatorVersion,
                                                  long records);
  // One record: a value per observable, in the order of the series given at creation.
  void append(long step, double time, const std::vector<double>& values);
  void flush();
  long records() const { return records_; }

 private:
  long long file_ = -1;  // hid_t
  std::vector<long long> step_, time_, value_;
  long records_ = 0;
};

// traj.h5: particle snapshots under /particles/trajectory (H5MD: position, velocity, angular_velocity as
// step/time/value; radius; box edges with the Lees-Edwards offset and strain as custom series) and contact
// snapshots under /contacts/<index> (i, j, state, normal_force, tangential_force, gap; step, time, strain).
// H5MD readers (MDAnalysis) need unit attributes they know: lengths (units of a) are labelled "Angstrom" and
// times (units of t*) "ps", MDAnalysis's base units, so that they pass the numbers through unchanged; each
// dataset's `thicket_unit` attribute says what the numbers are. A 2D monolayer's box has a y edge of the
// monolayer's thickness (twice the largest radius) and boundary "none" along y.
struct ContactSnapshot {
  std::vector<int> i, j, state;
  std::vector<double> normalForce, gap;
  std::vector<double> tangentialForce;  // 3 per contact
};

class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::string& path, const std::vector<double>& radius, const std::string& creatorVersion,
                   int dimension);
  // Resuming: reopens the file and drops snapshots after the first `snapshots` (a file that cannot be opened
  // is moved aside to traj.h5.broken and a new one started).
  static std::unique_ptr<TrajectoryWriter> resume(const std::string& path, const std::vector<double>& radius,
                                                  const std::string& creatorVersion, int dimension, long snapshots);
  ~TrajectoryWriter();
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;
  // positions, velocities, angular velocities: 3 per particle; box edges lx, ly, lz
  void append(long step, double time, double strain, const double box[3], double offset,
              const std::vector<double>& position, const std::vector<double>& velocity,
              const std::vector<double>& angularVelocity, const ContactSnapshot& contacts);
  long snapshots() const { return snapshots_; }

 private:
  TrajectoryWriter() = default;
  long long file_ = -1;
  long snapshots_ = 0;
  int n_ = 0;
  double monolayer_ = 0;  // 2D: the y edge written (twice the largest radius); 0 in 3D
};

// Called first thing: HDF5 must not close files itself at exit (after a failed close on a full disk its
// exit handler crashes); the writers close their files in their destructors.
void hdf5NoCleanupAtExit();

// "HDF5 x.y.z" for --version.
std::string hdf5Version();

}  // namespace thicket

namespace thicket {

// The collapse fit's loss landscapes: /alpha, /beta (the grid axes) and /mu_<k>/loss (alpha x beta) with
// an attribute mu, for `thicket fit`. Throws std::runtime_error.
void writeLandscapes(const std::string& path, const std::vector<double>& alpha, const std::vector<double>& beta,
                     const std::vector<double>& mus, const std::vector<std::vector<double>>& losses);

}  // namespace thicket
