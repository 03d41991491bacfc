#include "engine/analysis/analyzer.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/core/errors.h"

namespace thicket {

extern const char* kBuiltInJammingTable;  // generated from data/jamming_contact_numbers.csv

JammingTable JammingTable::parse(const std::string& text, const std::string& source) {
  JammingTable t;
  t.source_ = source;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line.rfind("d,mu,Z_J", 0) != 0)
        throw InputError(source + ":" + std::to_string(lineNo) + ": expected the header 'd,mu,Z_J,uncertainty'");
      header = true;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    auto number = [&](std::size_t k, const char* what) {
      if (k >= f.size()) throw InputError(source + ":" + std::to_string(lineNo) + ": missing " + what);
      char* end = nullptr;
      const double v = std::strtod(f[k].c_str(), &end);
      if (end == f[k].c_str() || *end != '\0' || std::isnan(v))
        throw InputError(source + ":" + std::to_string(lineNo) + ": " + what + " '" + f[k] + "' is not a number");
      return v;
    };
    const double d = number(0, "d"), mu = number(1, "mu"), zj = number(2, "Z_J");
    if (d != 2 && d != 3) throw InputError(source + ":" + std::to_string(lineNo) + ": d must be 2 or 3");
    if (mu < 0 || !(zj > 0) || std::isinf(zj))
      throw InputError(source + ":" + std::to_string(lineNo) + ": needs mu >= 0 and a positive finite Z_J");
    t.rows_.push_back({static_cast<int>(d), mu, zj});
  }
  if (!header) throw InputError(source + ": no 'd,mu,Z_J,uncertainty' header: not a jamming table");
  std::sort(t.rows_.begin(), t.rows_.end(), [](const Row& a, const Row& b) {
    return a.d != b.d ? a.d < b.d : a.mu < b.mu;
  });
  for (int d : {2, 3}) {
    const bool zero = std::any_of(t.rows_.begin(), t.rows_.end(), [&](const Row& r) { return r.d == d && r.mu == 0; });
    const bool inf = std::any_of(t.rows_.begin(), t.rows_.end(), [&](const Row& r) { return r.d == d && std::isinf(r.mu); });
    if (!zero || !inf)
      throw InputError(source + ": the table must cover the whole mu range in " + std::to_string(d) +
                       "D: rows for mu = 0 and mu = inf are needed");
  }
  return t;
}

JammingTable JammingTable::builtIn() { return parse(kBuiltInJammingTable, "built-in jamming_contact_numbers.csv"); }

JammingTable JammingTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the jamming table");
  std::stringstream s;
  s << in.rdbuf();
  return parse(s.str(), path);
}

double JammingTable::contactNumber(int d, double mu) const {
  std::vector<Row> finite;
  double zero = 0, inf = 0;
  for (const Row& r : rows_) {
    if (r.d != d) continue;
    if (r.mu == 0) zero = r.zj;
    else if (std::isinf(r.mu)) inf = r.zj;
    else finite.push_back(r);
  }
  if (mu == 0 || finite.empty()) return std::isinf(mu) ? inf : zero;
  if (std::isinf(mu)) return inf;
  if (mu < finite.front().mu) return zero;
  if (mu >= finite.back().mu) return finite.back().zj;
  for (std::size_t k = 0; k + 1 < finite.size(); ++k)
    if (mu < finite[k + 1].mu) {
      const double x0 = std::log10(finite[k].mu), x1 = std::log10(finite[k + 1].mu);
      const double w = (std::log10(mu) - x0) / (x1 - x0);
      return finite[k].zj + w * (finite[k + 1].zj - finite[k].zj);
    }
  return finite.back().zj;
}

const char* zAverageName(ZAverage a) {
  switch (a) {
    case ZAverage::kAll: return "all";
    case ZAverage::kContacting: return "contacting";
    case ZAverage::kNonRattler: return "non_rattler";
  }
  return "?";
}

ZAverage zAverageOf(const std::string& name) {
  for (int a = 0; a < kZAverages; ++a)
    if (name == zAverageName(static_cast<ZAverage>(a))) return static_cast<ZAverage>(a);
  throw InputError("analysis.z_average: '" + name + "' is not one of \"all\", \"contacting\", \"non_rattler\"");
}

ContactLabels contactLabelsOf(const std::string& name) {
  if (name == "law") return ContactLabels::kLaw;
  if (name == "lfdem_output") return ContactLabels::kLfdemOutput;
  throw InputError("analysis.labels: '" + name + "' is not one of \"law\", \"lfdem_output\"");
}

std::vector<int> lfdemOutputStates(const std::vector<int>& state, const std::vector<double>& fn,
                                   const std::vector<Vec3>& ft, const friction::Parameters& law) {
  std::vector<int> out = state;
  for (std::size_t k = 0; k < out.size(); ++k)
    if (out[k] == contact::kSliding) out[k] = friction::reappliedState(law, ft[k], fn[k]);
  return out;
}

ZCounts deriveCounts(const ZCounts& counts, const CensusOptions& o) {
  ZCounts c = counts;  // the counts as given, every derived value computed again
  c.Z = c.ZL = c.ZNL = c.ZRL = 0;
  const int particles = c.particles, locked = c.locked, sliding = c.sliding;
  const int contacts = c.frictionless + locked + sliding;
  const int L = locked + (o.slidingIsLocked ? sliding : 0);
  const int NL = contacts - L;
  if (particles > 0) {
    c.Z = 2.0 * contacts / particles;
    c.ZL = 2.0 * L / particles;
    c.ZNL = 2.0 * NL / particles;
    c.ZRL = 2.0 * c.rollingLocked / particles;
  }
  c.chi = o.weights.alpha * c.ZNL + o.weights.beta * c.ZL;
  if (o.weights.rolling != 0.0) c.chi += o.weights.rolling * c.ZRL;
  c.activation = contacts ? static_cast<double>(L) / contacts : 0.0;
  c.slidingFraction = contacts ? static_cast<double>(sliding) / contacts : 0.0;
  return c;
}

ContactCensus censusFromCounts(const ZCounts (&by)[kZAverages], const CensusOptions& o) {
  ContactCensus c;
  for (int a = 0; a < kZAverages; ++a)
    c.by[a] = deriveCounts(by[a], o);
  const ZCounts& all = c.by[static_cast<int>(ZAverage::kAll)];
  c.frictionless = all.frictionless;
  c.locked = all.locked;
  c.sliding = all.sliding;
  c.rollingLocked = all.rollingLocked;
  c.rollingSliding = all.rollingSliding;
  c.contacts = c.frictionless + c.locked + c.sliding;
  const ZCounts& chosen = c.by[static_cast<int>(o.average)];
  c.Z = chosen.Z;
  c.ZL = chosen.ZL;
  c.ZNL = chosen.ZNL;
  c.chi = chosen.chi;
  c.activation = chosen.activation;
  c.slidingFraction = chosen.slidingFraction;
  c.ZRL = chosen.ZRL;
  return c;
}

ContactCensus contactCensus(const std::vector<int>& first, const std::vector<int>& second,
                            const std::vector<int>& state, int n, const CensusOptions& o,
                            const std::vector<int>* rolling) {
  std::vector<int> degree(n, 0);
  std::vector<std::vector<int>> touching(n);
  ZCounts by[kZAverages];
  auto tally = [&](ZCounts& z, std::size_t k) {
    const int s = state[k];
    z.frictionless += s == contact::kFrictionless;
    z.locked += s == contact::kLocked;
    z.sliding += s == contact::kSliding;
    if (rolling && !rolling->empty()) {
      z.rollingLocked += (*rolling)[k] == rolling::kRollingLocked;
      z.rollingSliding += (*rolling)[k] == rolling::kRollingSliding;
    }
  };
  for (std::size_t k = 0; k < state.size(); ++k) {
    if (state[k] < contact::kFrictionless) continue;
    ++degree[first[k]];
    ++degree[second[k]];
    touching[first[k]].push_back(second[k]);
    touching[second[k]].push_back(first[k]);
    tally(by[0], k);
  }
  by[0].particles = n;
  by[1] = by[0];
  by[1].particles = static_cast<int>(std::count_if(degree.begin(), degree.end(), [](int z) { return z > 0; }));
  // rattlers: peel particles with fewer than rattlerContacts contacts until none is left
  std::vector<char> removed(n, 0);
  std::vector<int> queue;
  for (int i = 0; i < n; ++i)
    if (degree[i] < o.rattlerContacts) {
      removed[i] = 1;
      queue.push_back(i);
    }
  while (!queue.empty()) {
    const int i = queue.back();
    queue.pop_back();
    for (int j : touching[i])
      if (!removed[j] && --degree[j] < o.rattlerContacts) {
        removed[j] = 1;
        queue.push_back(j);
      }
  }
  for (int i = 0; i < n; ++i) by[2].particles += !removed[i];
  for (std::size_t k = 0; k < state.size(); ++k)
    if (state[k] >= contact::kFrictionless && !removed[first[k]] && !removed[second[k]]) tally(by[2], k);
  return censusFromCounts(by, o);
}

}  // namespace thicket
