#include "engine/core/timing.h"

#include <cmath>
#include <cstdio>

namespace thicket {

std::string humanSeconds(double s) {
  char b[32];
  if (s < 120) std::snprintf(b, sizeof b, "%.0fs", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.0fm%02.0fs", std::floor(s / 60), std::fmod(s, 60));
  else std::snprintf(b, sizeof b, "%.1fh", s / 3600);
  return b;
}


std::string Timers::table(double total) const {
  std::string out = "region                 seconds   share\n";
  char line[128];
  double named = 0;
  for (int r = 0; r < static_cast<int>(Region::kCount); ++r) {
    const double s = seconds_[r];
    named += s;
    std::snprintf(line, sizeof line, "%-20s %9.3f  %5.1f%%\n", regionName(static_cast<Region>(r)), s,
                  total > 0 ? 100 * s / total : 0.0);
    out += line;
  }
  const double other = total > named ? total - named : 0.0;
  std::snprintf(line, sizeof line, "%-20s %9.3f  %5.1f%%\n", "other", other, total > 0 ? 100 * other / total : 0.0);
  out += line;
  std::snprintf(line, sizeof line, "%-20s %9.3f\n", "total", total);
  out += line;
  return out;
}

}  // namespace thicket
