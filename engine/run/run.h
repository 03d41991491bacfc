// One simulation from a validated scene: packing, output directory, the time loop, summary and timing.
#pragma once
#include <string>

#include "engine/analysis/analyzer.h"
#include "engine/core/model.h"
#include "engine/core/particles.h"
#include "engine/config/scene.h"

namespace thicket {

struct Checkpoint;

struct RunOptions {
  std::string outDir;
  int threads = 1;
  int solverThreads = 1;  // --solver-threads: CHOLMOD's OpenMP regions and BLAS
  std::string version = "unknown";
  const Checkpoint* resume = nullptr;  // continue from this checkpoint (thicket run --resume)
  bool overwrite = false;              // replace an earlier run in outDir (otherwise refused)
};

// The packing a scene asks for (generated or imported and checked). Updates the scene's system keys from
// an imported file. Throws InputError.
Packing preparePacking(Scene& scene);
// The physical model of a scene.
Model modelOf(const Scene& scene);
// alpha and beta of chi (docs/analysis.md §2): fixed values, or 1/(2d) and 1/Z_J(mu) from the jamming table.
ChiWeights chiWeightsOf(const Scene& scene);
// Exit status: 0 completed, 2 the physics stopped the run. Throws InputError for bad input.
int runScene(Scene scene, const RunOptions& options);

}  // namespace thicket
