#include "engine/analysis/steady_state.h"

#include <algorithm>
#include <cmath>

namespace thicket {

namespace {

// Block averages over strain >= transient: `average(lo, hi)` gives the value over records lo..hi.
template <class Average>
SteadyValue blockAverage(const History& h, double transient, double minBlock, Average average) {
  SteadyValue out;
  const int n = static_cast<int>(h.strain.size());
  int first = 0;
  while (first < n && h.strain[first] < transient - 1e-12) ++first;
  const double window = n > 0 && first < n ? h.strain[n - 1] - h.strain[first] : 0.0;
  const int blocks = static_cast<int>(std::floor(window / minBlock + 1e-9));
  if (n - first < 2 || window <= 0) {
    out.note = "window too short: " + std::to_string(std::max(n - first, 0)) +
               " record(s) after the transient (2 needed for a value)";
    return out;
  }
  if (blocks < kMinBlocks) {  // the mean is well defined, its error bar is not
    out.ok = true;
    out.value = average(first, n - 1);
    out.blocks = std::max(blocks, 0);
    out.note = "no error bar: " + std::to_string(window) + " strain after the transient gives " +
               std::to_string(out.blocks) + " blocks of " + std::to_string(minBlock) + " (" +
               std::to_string(kMinBlocks) + " needed)";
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
  std::vector<double> per(blocks);
  double mean = 0;
  for (int b = 0; b < blocks; ++b) {
    per[b] = average(edge[b], edge[b + 1]);
    mean += per[b] / blocks;
  }
  double var = 0;
  for (double v : per) var += (v - mean) * (v - mean);
  var /= (blocks - 1);
  out.ok = out.hasError = true;
  out.value = average(first, n - 1);
  out.error = std::sqrt(var / blocks);
  out.blocks = blocks;
  return out;
}

double timeAverage(const History& h, const std::vector<double>& v, int lo, int hi) {
  double s = 0, t = 0;
  for (int k = lo; k < hi; ++k) {
    const double dt = h.time[k + 1] - h.time[k];
    s += 0.5 * (v[k] + v[k + 1]) * dt;
    t += dt;
  }
  return t > 0 ? s / t : v[hi];
}

}  // namespace

SteadyValue steadyViscosity(const History& h, double transient, bool stressControlled, double stress,
                            double minBlock) {
  if (!stressControlled) return steadyAverage(h, h.viscosity, transient, minBlock);
  return blockAverage(h, transient, minBlock, [&](int lo, int hi) {
    const double rate = (h.strain[hi] - h.strain[lo]) / (h.time[hi] - h.time[lo]);  // <rate>_t
    return stress / rate;
  });
}

SteadyValue steadyAverage(const History& h, const std::vector<double>& v, double transient, double minBlock) {
  return blockAverage(h, transient, minBlock, [&](int lo, int hi) { return timeAverage(h, v, lo, hi); });
}

}  // namespace thicket
