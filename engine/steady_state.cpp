#include "engine/steady_state.h"

#include <algorithm>
#include <cmath>

namespace thicket {

SteadyValue steadyViscosity(const History& h, double transient, bool stressControlled, double stress,
                            double minBlock) {
  SteadyValue out;
  const int n = static_cast<int>(h.strain.size());
  int first = 0;
  while (first < n && h.strain[first] < transient - 1e-12) ++first;
  const double window = n > 0 && first < n ? h.strain[n - 1] - h.strain[first] : 0.0;
  const int blocks = static_cast<int>(std::floor(window / minBlock + 1e-9));
  if (blocks < 4) {
    out.note = "window too short: " + std::to_string(window) + " strain after the transient gives " +
               std::to_string(std::max(blocks, 0)) + " blocks of " + std::to_string(minBlock) + " (4 needed)";
    return out;
  }
  // Block b spans records [edge[b], edge[b+1]]; edges are the records nearest to equal strain divisions.
  std::vector<int> edge(blocks + 1);
  edge[0] = first;
  edge[blocks] = n - 1;
  for (int b = 1; b < blocks; ++b) {
    const double target = h.strain[first] + window * b / blocks;
    int k = edge[b - 1];
    while (k < n - 1 && h.strain[k] < target) ++k;
    edge[b] = k;
  }
  auto average = [&](int lo, int hi) {
    if (stressControlled) {
      const double rate = (h.strain[hi] - h.strain[lo]) / (h.time[hi] - h.time[lo]);
      return stress / rate;
    }
    double s = 0, t = 0;  // time average of eta_r, trapezoidal
    for (int k = lo; k < hi; ++k) {
      const double dt = h.time[k + 1] - h.time[k];
      s += 0.5 * (h.viscosity[k] + h.viscosity[k + 1]) * dt;
      t += dt;
    }
    return s / t;
  };
  std::vector<double> per(blocks);
  double mean = 0;
  for (int b = 0; b < blocks; ++b) {
    per[b] = average(edge[b], edge[b + 1]);
    mean += per[b] / blocks;
  }
  double var = 0;
  for (double v : per) var += (v - mean) * (v - mean);
  var /= (blocks - 1);
  out.ok = true;
  out.value = average(first, n - 1);
  out.error = std::sqrt(var / blocks);
  out.blocks = blocks;
  return out;
}

}  // namespace thicket
