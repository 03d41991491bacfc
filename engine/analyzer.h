// The embedded analyzer (analysis.md §1-§2): contact classes from the live pair states, Z, Z_L, Z_NL, the
// constraint ratio chi = alpha Z_NL + beta Z_L, the activation f = Z_L/(Z_L + Z_NL) and the sliding
// fraction, computed in the engine at every output record.
#pragma once
#include <string>
#include <vector>

#include "engine/pairs.h"

namespace thicket {

// Z_J(mu) of dry frictional packings (../shared/data/jamming_contact_numbers.csv by default; a copy is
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
};

struct ContactCensus {
  int contacts = 0, frictionless = 0, locked = 0, sliding = 0;  // states 1, 2, 3
  double Z = 0, ZL = 0, ZNL = 0, chi = 0, activation = 0, slidingFraction = 0;
};

// Counts over contact pairs (state >= 1). slidingIsLocked moves state 3 into the locked class (Fig. S1B).
ContactCensus contactCensus(const std::vector<int>& state, int particles, ChiWeights w, bool slidingIsLocked);

}  // namespace thicket
