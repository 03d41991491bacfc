// Particles renumbered along a Z-order (Morton) curve of the box, so that neighbours in space are
// neighbours in memory (`run.particle_order = "spatial"`, the default; docs/performance.md).
// The pair loops then touch nearby entries, and at 2 threads each thread's particles mostly pair with its
// own: on the development VM a cache line costs ~500 ns between cores, and S3 ran 1.19-1.42x faster. Once, at
// the start of a run; `Packing::label` keeps each particle's input index, and every per-particle output is
// written back in input order (inInputOrder).
#pragma once
#include <vector>

#include "engine/core/particles.h"

namespace thicket {

// The permutation k -> input index that sorts the particles by the Morton key of their cell (cells of about
// one mean radius, at most 2^16 per side in 2D and 2^10 in 3D); ties keep the input order.
std::vector<int> spatialOrder(const Packing& p);

// p renumbered by spatialOrder, with p.label set (composed with any label p already had).
Packing inSpatialOrder(Packing p);

// Per-particle values v (in the packing's order) in the input order: out[label[k]] = v[k].
template <class T>
std::vector<T> inInputOrder(const Packing& p, const std::vector<T>& v) {
  if (p.label.empty()) return v;
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) out[p.label[k]] = v[k];
  return out;
}

}  // namespace thicket
