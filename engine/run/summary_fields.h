// The steady-state fields of summary.json, written alike by a live run and by thicket analyze.
#pragma once
#include <algorithm>
#include <string>
#include <vector>

#include "engine/files/json.h"
#include "engine/analysis/steady_state.h"

namespace thicket {

// A value whenever the window has two records; its error bar only with enough blocks; the note says which.
inline void putViscosity(JsonObject& j, const SteadyValue& eta) {
  if (eta.ok) j.number("eta_r", eta.value); else j.null("eta_r");
  if (eta.hasError) j.number("eta_r_err", eta.error); else j.null("eta_r_err");
  j.integer("eta_r_blocks", eta.blocks);
  if (!eta.hasError) j.string("eta_r_note", eta.note);
}

inline void putSteady(JsonObject& j, const std::string& name, const SteadyValue& v) {
  if (v.ok) j.number(name, v.value); else j.null(name);
  if (v.hasError) j.number(name + "_err", v.error); else j.null(name + "_err");
}

// Z_L, Z_NL, chi, activation, sliding_fraction: time averages over strain >= transientEnd.
inline void putCensusAverages(JsonObject& j, const History& h, double transientEnd) {
  const std::pair<const char*, const std::vector<double>*> averaged[] = {
      {"Z_L", &h.ZL}, {"Z_NL", &h.ZNL}, {"chi", &h.chi}, {"activation", &h.activation}, {"sliding_fraction", &h.sliding}};
  for (const auto& [name, series] : averaged) putSteady(j, name, steadyAverage(h, *series, transientEnd));
}

// The median S_max/N of the pebble-game records at strain >= transientEnd (null when there are none).
inline void putSMaxMedian(JsonObject& j, const std::vector<double>& strain, const std::vector<double>& fraction,
                          double transientEnd, double eps) {
  std::vector<double> s;
  for (std::size_t k = 0; k < strain.size(); ++k)
    if (strain[k] >= transientEnd - eps) s.push_back(fraction[k]);
  if (s.empty()) {
    j.null("s_max_fraction_median");
    return;
  }
  std::sort(s.begin(), s.end());
  const std::size_t m = s.size();
  j.number("s_max_fraction_median", m % 2 ? s[m / 2] : 0.5 * (s[m / 2 - 1] + s[m / 2]));
  j.integer("rigidity_records", static_cast<long>(m));
}

}  // namespace thicket
