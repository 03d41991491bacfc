#include "engine/analysis/flow_watch.h"

#include <algorithm>

namespace thicket {

void StoppedFlowRule::add(FlowWatch& w, double time, double strain) const {
  if (w.time.empty()) {
    w.time.push_back(time);
    w.strain.push_back(strain);
    return;
  }
  if (time <= w.time.back() || time - w.time.back() < window(w, time - w.time.front()) / kSamples) return;
  w.time.push_back(time);
  w.strain.push_back(strain);
  // Keep the start and the samples over twice the window, with the one just before them.
  const double reach = time - 2 * window(w, time - w.time.front());
  std::size_t k = 1;
  while (k + 1 < w.time.size() && w.time[k + 1] <= reach) ++k;
  if (k > 1) {
    w.time.erase(w.time.begin() + 1, w.time.begin() + static_cast<long>(k));
    w.strain.erase(w.strain.begin() + 1, w.strain.begin() + static_cast<long>(k));
  }
}

double StoppedFlowRule::window(const FlowWatch& w, double elapsed) const {
  const double mean = meanRate(w);
  double window = elapsed / 2;
  if (mean > 0) window = std::min(window, kWindowStrain / mean);
  return std::max(window, minWindow_);
}

double StoppedFlowRule::meanRate(const FlowWatch& w) {
  if (w.time.size() < 2) return 0;
  const double elapsed = w.time.back() - w.time.front();
  return elapsed > 0 ? (w.strain.back() - w.strain.front()) / elapsed : 0;
}

double StoppedFlowRule::strainAt(const FlowWatch& w, double t) const {
  const auto it = std::lower_bound(w.time.begin(), w.time.end(), t);
  if (it == w.time.begin()) return w.strain.front();
  if (it == w.time.end()) return w.strain.back();
  const std::size_t k = static_cast<std::size_t>(it - w.time.begin());
  const double f = (t - w.time[k - 1]) / (w.time[k] - w.time[k - 1]);
  return w.strain[k - 1] + f * (w.strain[k] - w.strain[k - 1]);
}

FlowVerdict StoppedFlowRule::verdict(const FlowWatch& w) const {
  FlowVerdict v;
  if (w.time.size() < 2) return v;
  const double t = w.time.back(), elapsed = t - w.time.front();
  if (elapsed < 2 * minWindow_) return v;
  const double window = this->window(w, elapsed);
  const double before = strainAt(w, t - window) - w.strain.front(), beforeTime = elapsed - window;
  v.window = window;
  v.advance = w.strain.back() - strainAt(w, t - window);
  v.expected = before > 0 && beforeTime > 0 ? before / beforeTime * window : 0;
  v.stopped = v.advance <= kFraction * v.expected;
  return v;
}

}  // namespace thicket
