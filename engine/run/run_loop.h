// The time loop of one run (docs/physics.md §4.7, §4.10): evaluate, record on the output schedule, choose the
// step, move; stop with a reason on numerical failure; summary.json and the timing table at the end.
#pragma once
#include "engine/core/model.h"
#include "engine/core/particles.h"
#include "engine/run/run.h"
#include "engine/config/scene.h"

namespace thicket {

template <int D>
int runLoop(const Scene& scene, Packing packing, const Model& model, const ChiWeights& weights,
            const RunOptions& options);

// The resolved scene without the keys a continued run may change (strain_end, progress and checkpoint
// intervals): a checkpoint resumes only under the same key.
std::string checkpointSceneKey(const Scene& scene);
// Whether a checkpoint's stored key was written under this scene: the same text, or a scene written before
// some keys existed whose text, read with those keys at their defaults, gives the same key.
bool checkpointSceneMatches(const std::string& stored, const Scene& scene);

}  // namespace thicket
