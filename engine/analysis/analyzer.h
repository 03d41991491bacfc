// The embedded analyzer (docs/analysis.md §1-§2): contact classes from the live pair states, Z, Z_L, Z_NL, the
// constraint ratio chi = alpha Z_NL + beta Z_L, the activation f = Z_L/(Z_L + Z_NL) and the sliding
// fraction, computed in the engine at every output record.
#pragma once
#include "engine/analysis/census_choices.h"
#include <string>
#include <vector>

#include "engine/physics/pairs.h"
#include "kernels/friction.h"

namespace thicket {

// Z_J(mu) of dry frictional packings (data/jamming_contact_numbers.csv by default; a copy is
// compiled in). Linear in log10(mu) between rows with positive finite mu; below the smallest positive mu
// the mu = 0 row; above the largest finite mu that row's value, and the inf row for mu = inf.
class JammingTable {
 public:
  static JammingTable parse(const std::string& text, const std::string& source);  // throws InputError
  static JammingTable builtIn();
  static JammingTable read(const std::string& path);
  double contactNumber(int dimension, double mu) const;
  std::string source() const { return source_; }

 private:
  struct Row {
    int d;
    double mu, zj;
  };
  std::vector<Row> rows_;
  std::string source_;
};

struct ChiWeights {
  double alpha = 0.25, beta = 1.0 / 3;
  double rolling = 0.0;  // gamma of an optional rolling term gamma Z_RL (analysis.rolling_weight; 0: none)
};

const char* zAverageName(ZAverage a);        // "all", "contacting", "non_rattler"
ZAverage zAverageOf(const std::string& name);  // throws InputError
ContactLabels contactLabelsOf(const std::string& name);  // "law", "lfdem_output"; throws InputError

// The states with every sliding contact (state 3) relabelled as LF_DEM's output writes it; fn[k] the normal
// spring force, ft[k] the tangential spring force of contact k.
std::vector<int> lfdemOutputStates(const std::vector<int>& state, const std::vector<double>& fn,
                                   const std::vector<Vec3>& ft, const friction::Parameters& law);

struct CensusOptions {
  ChiWeights weights;
  bool slidingIsLocked = false;   // state 3 counted as locked (the paper's Fig. S1B)
  ZAverage average = ZAverage::kNonRattler;
  int rattlerContacts = 2;        // non_rattler: a particle with fewer contacts than this is a rattler
};

// The contacts of one particle set, by state, and the counts per particle derived from them.
struct ZCounts {
  int particles = 0, frictionless = 0, locked = 0, sliding = 0;  // states 1, 2, 3
  int rollingLocked = 0, rollingSliding = 0;                      // rolling states (rolling friction)
  double Z = 0, ZL = 0, ZNL = 0, chi = 0, activation = 0, slidingFraction = 0;
  double ZRL = 0;  // rolling-locked contacts per particle
};

// The derived values of a set from its counts (particles and the state counts; Z = 0 for an empty set).
ZCounts deriveCounts(const ZCounts& counts, const CensusOptions& o);

struct ContactCensus {
  int contacts = 0, frictionless = 0, locked = 0, sliding = 0;  // all contacts, states 1, 2, 3
  int rollingLocked = 0, rollingSliding = 0;                     // all contacts, rolling states
  double Z = 0, ZL = 0, ZNL = 0, chi = 0, activation = 0, slidingFraction = 0;  // the chosen average
  double ZRL = 0;
  ZCounts by[kZAverages];  // every average, indexed by ZAverage
};

// Counts over the contact pairs (state >= 1) of a pair list (first[k], second[k], state[k]) of n particles;
// with rolling friction, rolling[k] the pair's rolling state (kernels/rolling.h).
ContactCensus contactCensus(const std::vector<int>& first, const std::vector<int>& second,
                            const std::vector<int>& state, int n, const CensusOptions& o,
                            const std::vector<int>* rolling = nullptr);

// The census from counts already taken (a stored run): by[a] holds particles and state counts of each set.
ContactCensus censusFromCounts(const ZCounts (&by)[kZAverages], const CensusOptions& o);

}  // namespace thicket
