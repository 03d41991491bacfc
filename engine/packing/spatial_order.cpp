#include "engine/packing/spatial_order.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

namespace thicket {

namespace {

// The bits of x spread to every `stride`-th bit (stride 2 in 2D, 3 in 3D).
std::uint64_t spread(std::uint64_t x, int bits, int stride) {
  std::uint64_t out = 0;
  for (int b = 0; b < bits; ++b) out |= ((x >> b) & 1u) << (stride * b);
  return out;
}

}  // namespace

std::vector<int> spatialOrder(const Packing& p) {
  const int n = p.size();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  if (n < 2) return order;
  const double amean = std::accumulate(p.radius.begin(), p.radius.end(), 0.0) / n;
  const bool three = p.dimension == 3;
  const int maxBits = three ? 10 : 16;
  const double edges[3] = {p.box.lx, p.box.ly, p.box.lz};
  int cells[3], bits[3];
  for (int d = 0; d < 3; ++d) {
    bits[d] = 0;
    while (bits[d] < maxBits && (1 << bits[d]) * amean < edges[d]) ++bits[d];
    cells[d] = 1 << bits[d];
  }
  const int axes[3] = {0, 2, 1};  // x and z (the 2D plane) first, then y in 3D
  const int dims = three ? 3 : 2, bitsMax = *std::max_element(bits, bits + 3);
  std::vector<std::uint64_t> key(n, 0);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < dims; ++a) {
      const int d = axes[a];
      const double u = edges[d] > 0 ? p.position[i][d] / edges[d] : 0.0;  // positions lie in [0, L)
      const auto c = static_cast<std::uint64_t>(std::clamp(static_cast<int>(std::floor(u * cells[d])), 0, cells[d] - 1));
      key[i] |= spread(c, bitsMax, dims) << a;
    }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

Packing inSpatialOrder(Packing p) {
  const std::vector<int> order = spatialOrder(p);
  const int n = p.size();
  std::vector<Vec3> position(n);
  std::vector<double> radius(n);
  std::vector<int> label(n);
  for (int k = 0; k < n; ++k) {
    position[k] = p.position[order[k]];
    radius[k] = p.radius[order[k]];
    label[k] = p.label.empty() ? order[k] : p.label[order[k]];
  }
  p.position = std::move(position);
  p.radius = std::move(radius);
  p.label = std::move(label);
  return p;
}

}  // namespace thicket
