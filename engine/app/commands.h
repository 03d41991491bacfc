// The subcommands beyond `run`, `init` and `sweep` (engine/sweep/sweep.h), each in its own file: rigidity
// (rigidity_command.cpp), fit (fit_command.cpp) and analyze (analyze_command.cpp). Each returns the exit status
// and throws InputError for bad input.
#pragma once
#include <cmath>
#include <string>
#include <vector>

namespace thicket {

struct RigidityRequest {
  std::string path;
  std::string format;    // "" = from the file (.h5: traj-h5; commas: rigidlibrary-lattice; else rigidlibrary-sim)
  long snapshot = -1;    // traj.h5: which snapshot (-1 the last)
  int particles = 0;     // > 0: the number of disks (text formats count up to the largest index)
  bool members = false;  // also list each cluster's disks
  std::string labels = "law";  // traj.h5: "law" or "lfdem_output" (analysis.labels, with the run's friction law)
  bool contacts = false;       // also list the contacts the game played: i, j, state (2 locked, 3 sliding)
};
int rigidityCommand(const RigidityRequest& r);

struct FitRequest {
  std::string summary, outDir;
  int grid = 101;
  // grid ranges; NaN: alpha 1/(2d) +- 0.05, beta from 1/(2d) - 0.03 to 1/(d+1) + 0.03
  double alphaLo = NAN, alphaHi = NAN, betaLo = NAN, betaHi = NAN;
  double bestFraction = 0.05;   // T = the loss spread of this best fraction of the grid
  double tailQuantile = 0.9;    // the diverging tail: log10 eta_r above this quantile of the mu's data,
  int tailMinPoints = 3;        // and at least this many points (docs/physics-choices.md, the fit's tail)
  std::string statusFilter = "completed";  // rows with another status are dropped (with a warning); "" keeps all
  int restarts = 8;
  long seed = 1;
};
int fitCommand(const FitRequest& r);

struct AnalyzeRequest {
  std::string path;               // a thicket run directory, or an LF_DEM output (directory or data_ file)
  std::string outDir;             // "" = PATH/analysis (LF_DEM: analysis_<run> beside its data_ file)
  std::vector<std::string> sets;  // analysis.* and run.transient (and contact.mu for LF_DEM)
  std::string version;
};
int analyzeCommand(const AnalyzeRequest& r);

}  // namespace thicket
