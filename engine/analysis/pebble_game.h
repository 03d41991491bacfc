// Rigid clusters of a 2D frictional contact network: the (3,3) pebble game of Jacobs and Hendrickson
// (docs/analysis.md §5). Each disk is a body with 3 pebbles (two translations, one rotation); a locked contact
// is 2 bonds, a sliding contact 1, a frictionless contact none. Pure: no I/O, no threads.
#pragma once
#include <vector>

namespace thicket {

struct RigidContact {
  int i = 0, j = 0;
  int bonds = 0;  // 2 locked, 1 sliding, 0 frictionless or near
};

struct RigidityResult {
  int particles = 0, contacts = 0, bonds = 0, redundantBonds = 0, freePebbles = 0;
  std::vector<int> clusterSizes;  // rigid clusters (2 or more disks), largest first
  std::vector<int> clusterOf;     // per disk: index into clusterSizes, or -1
  int sMax() const { return clusterSizes.empty() ? 0 : clusterSizes.front(); }
};

// The bonds a contact state carries (docs/physics.md §3.4 states): 2 for 2, 1 for 3, else 0.
inline int bondsOfState(int state) { return state == 2 ? 2 : state == 3 ? 1 : 0; }

// Plays the game over all bonds, in the order given, then decomposes into rigid clusters. Indices must lie
// in [0, particles) and i != j (the caller checks; this asserts nothing and throws std::invalid_argument).
RigidityResult playPebbleGame(int particles, const std::vector<RigidContact>& contacts);

}  // namespace thicket
