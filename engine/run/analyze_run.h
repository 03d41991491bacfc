// A finished run analysed again (thicket analyze, docs/outputs.md): a thicket run directory (its rheo.h5
// and, for the pebble game, traj.h5 or rigidity.h5) or an LF_DEM output (data_ and int_ files) read into one
// form, then the census, the pebble game and the steady-state averages written as a live run would:
// OUT/rheo.h5, OUT/rigidity.h5 (2D, with contact networks) and OUT/summary.json.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "engine/analysis/analyzer.h"
#include "engine/analysis/steady_state.h"
#include "engine/config/scene.h"
#include "engine/io/h5_reader.h"
#include "engine/io/lfdem_output.h"

namespace thicket {

// What the analyzer needs of a finished run, whichever code wrote it.
struct FinishedRun {
  std::string source, code, status = "completed";
  int dimension = 2, particles = 0;
  History rheology;  // strain, time, shear rate, viscosity of every rheology record
  // the census records: raw counts per average (thicket's streamed counts) or, when counts is empty,
  // the contact networks themselves
  std::vector<long> step;
  std::vector<double> time, strain;
  std::vector<std::array<ZCounts, kZAverages>> counts;
  std::vector<ContactNetwork> networks;  // census (when counts is empty) and pebble game (2D)
  std::vector<double> rigidityStrain, sMaxFraction;  // a stored pebble game when there are no networks
};

FinishedRun finishedThicketRun(const std::string& dir, const Scene& scene);
FinishedRun finishedLfdemRun(const LfdemRun& run);
// Writes the analysis into outDir; returns the exit status.
int analyzeFinishedRun(FinishedRun run, const Scene& scene, const std::string& outDir, const std::string& version);

}  // namespace thicket
