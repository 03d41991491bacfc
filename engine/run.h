// One simulation from a validated scene: packing, output directory, the time loop, summary and timing.
#pragma once
#include <string>

#include "engine/model.h"
#include "engine/particles.h"
#include "engine/scene.h"

namespace thicket {

struct RunOptions {
  std::string outDir;
  int threads = 1;
  std::string version = "unknown";
};

// The packing a scene asks for (generated or imported and checked). Updates the scene's system keys from
// an imported file. Throws InputError.
Packing preparePacking(Scene& scene);
// The physical model of a scene.
Model modelOf(const Scene& scene);
// Exit status: 0 completed, 2 the physics stopped the run. Throws InputError for bad input.
int runScene(Scene scene, const RunOptions& options);

}  // namespace thicket
