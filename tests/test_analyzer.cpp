// The analyzer on hand-built contact sets, and the jamming table (docs/analysis.md §1-§2).
#include <gtest/gtest.h>

#include "engine/analysis/analyzer.h"
#include "engine/config/config.h"
#include "engine/files/packing_io.h"
#include "engine/run/run.h"

using namespace thicket;

TEST(Analyzer, JammingTableInterpolatesInLogMu) {
  const JammingTable t = JammingTable::builtIn();
  EXPECT_DOUBLE_EQ(t.contactNumber(2, 0.0), 4.0);
  EXPECT_DOUBLE_EQ(t.contactNumber(3, 0.0), 6.0);
  EXPECT_DOUBLE_EQ(t.contactNumber(2, INFINITY), 3.0);
  EXPECT_DOUBLE_EQ(t.contactNumber(3, INFINITY), 4.0);
  EXPECT_DOUBLE_EQ(t.contactNumber(2, 1.0), 3.1);
  EXPECT_DOUBLE_EQ(t.contactNumber(3, 0.3), 4.5);
  EXPECT_NEAR(t.contactNumber(2, 0.7), 3.15 - 0.05 * std::log10(0.7 / 0.5) / std::log10(2.0), 1e-12);
  EXPECT_NEAR(t.contactNumber(3, 0.005), 5.95 - 0.25 * std::log10(5.0), 1e-12);
  EXPECT_DOUBLE_EQ(t.contactNumber(2, 0.001), 4.0);   // below the smallest positive mu: the mu = 0 row
  EXPECT_DOUBLE_EQ(t.contactNumber(2, 100.0), 3.02);  // above the largest finite mu: that row
}

TEST(Analyzer, BadJammingTablesNameTheLine) {
  auto message = [](const std::string& text) {
    try {
      JammingTable::parse(text, "table.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "d,mu,Z_J,uncertainty\n";
  EXPECT_NE(message(head + "2,0,4,0\n2,abc,3.5,0\n").find("table.csv:3: mu 'abc' is not a number"), std::string::npos);
  EXPECT_NE(message(head + "2,0,4,0\n2,inf,3,0\n3,0,6,0\n").find("mu = 0 and mu = inf"), std::string::npos);
  EXPECT_NE(message("x,y\n").find("expected the header"), std::string::npos);
  EXPECT_NE(message("").find("not a jamming table"), std::string::npos);
  EXPECT_NE(message(head + "2,0,-4,0\n").find("positive finite Z_J"), std::string::npos);
}

namespace {
CensusOptions optionsFor(int d, ZAverage a, bool slidingIsLocked = false) {
  return CensusOptions{ChiWeights{1.0 / (2 * d), d == 2 ? 1 / 3.1 : 1 / 4.15}, slidingIsLocked, a, 2};
}
}  // namespace

TEST(Analyzer, CensusOnAHandBuiltContactSet) {
  // 10 particles; listed pairs (first, second, state), state 0 = near pair, not a contact. The contacts form
  // a triangle 0-1-2 (states 1, 2, 2), a tail 2-3 (3) and an isolated pair 4-5 (1); 6-9 touch nothing.
  const std::vector<int> first = {6, 0, 1, 0, 2, 4, 7}, second = {7, 1, 2, 2, 3, 5, 8};
  const std::vector<int> states = {0, 1, 2, 2, 3, 1, 0};
  for (int d : {2, 3}) {
    const CensusOptions all = optionsFor(d, ZAverage::kAll);
    const ChiWeights w = all.weights;
    const ContactCensus c = contactCensus(first, second, states, 10, all);
    EXPECT_EQ(c.contacts, 5);
    EXPECT_EQ(c.frictionless, 2);
    EXPECT_EQ(c.locked, 2);
    EXPECT_EQ(c.sliding, 1);
    EXPECT_DOUBLE_EQ(c.Z, 1.0);
    EXPECT_DOUBLE_EQ(c.ZL, 0.4);
    EXPECT_DOUBLE_EQ(c.ZNL, 0.6);
    EXPECT_DOUBLE_EQ(c.chi, w.alpha * 0.6 + w.beta * 0.4);
    EXPECT_DOUBLE_EQ(c.activation, 0.4);
    EXPECT_DOUBLE_EQ(c.slidingFraction, 0.2);
    // contacting: the 6 particles 0-5 share the same 5 contacts
    const ZCounts& touching = c.by[static_cast<int>(ZAverage::kContacting)];
    EXPECT_EQ(touching.particles, 6);
    EXPECT_DOUBLE_EQ(touching.Z, 10.0 / 6);
    EXPECT_DOUBLE_EQ(touching.ZL, 4.0 / 6);
    EXPECT_DOUBLE_EQ(touching.ZNL, 6.0 / 6);
    // non_rattler (fewer than 2 contacts): 3 goes, then 4 and 5; the triangle stays with its 3 contacts
    const ZCounts& backbone = c.by[static_cast<int>(ZAverage::kNonRattler)];
    EXPECT_EQ(backbone.particles, 3);
    EXPECT_EQ(backbone.frictionless, 1);
    EXPECT_EQ(backbone.locked, 2);
    EXPECT_EQ(backbone.sliding, 0);
    EXPECT_DOUBLE_EQ(backbone.Z, 2.0);
    EXPECT_DOUBLE_EQ(backbone.ZL, 4.0 / 3);
    EXPECT_DOUBLE_EQ(backbone.ZNL, 2.0 / 3);
    EXPECT_DOUBLE_EQ(backbone.chi, w.alpha * 2.0 / 3 + w.beta * 4.0 / 3);
    // the chosen average is the one that feeds Z, Z_L, Z_NL, chi
    const ContactCensus n = contactCensus(first, second, states, 10, optionsFor(d, ZAverage::kNonRattler));
    EXPECT_DOUBLE_EQ(n.chi, backbone.chi);
    EXPECT_DOUBLE_EQ(n.activation, 2.0 / 3);
    EXPECT_EQ(n.contacts, 5);  // the raw counts stay those of all contacts
    const ContactCensus t = contactCensus(first, second, states, 10, optionsFor(d, ZAverage::kContacting));
    EXPECT_DOUBLE_EQ(t.ZL, 4.0 / 6);
    const ContactCensus s = contactCensus(first, second, states, 10, optionsFor(d, ZAverage::kAll, true));
    EXPECT_DOUBLE_EQ(s.ZL, 0.6);  // sliding counted as locked
    EXPECT_DOUBLE_EQ(s.ZNL, 0.4);
    EXPECT_DOUBLE_EQ(s.chi, w.alpha * 0.4 + w.beta * 0.6);
    EXPECT_DOUBLE_EQ(s.slidingFraction, 0.2);
  }
}

TEST(Analyzer, RattlerRemovalCascadesAndHonoursItsThreshold) {
  // a chain 0-1-2-3 hanging off a square 3-4-5-6 with one diagonal 4-6 (all frictionless)
  const std::vector<int> first = {0, 1, 2, 3, 4, 5, 6, 4}, second = {1, 2, 3, 4, 5, 6, 3, 6};
  const std::vector<int> states(first.size(), 1);
  CensusOptions o = optionsFor(2, ZAverage::kNonRattler);
  const ContactCensus two = contactCensus(first, second, states, 7, o);
  const ZCounts& b2 = two.by[static_cast<int>(ZAverage::kNonRattler)];
  EXPECT_EQ(b2.particles, 4);  // the chain peels off one particle at a time
  EXPECT_EQ(b2.frictionless, 5);
  EXPECT_DOUBLE_EQ(b2.Z, 2.5);
  o.rattlerContacts = 3;  // the d + 1 count of a frictionless disk: 1, 2 and 5 have 2, and the rest peels
  const ZCounts& b3 = contactCensus(first, second, states, 7, o).by[static_cast<int>(ZAverage::kNonRattler)];
  EXPECT_EQ(b3.particles, 0);
  EXPECT_DOUBLE_EQ(b3.Z, 0.0);
}

TEST(Analyzer, CensusFromStoredCountsMatchesTheLiveOne) {
  const std::vector<int> first = {0, 1, 0, 2, 4}, second = {1, 2, 2, 3, 5};
  const std::vector<int> states = {3, 2, 2, 1, 1};
  for (bool locked : {false, true}) {
    const CensusOptions o = optionsFor(2, ZAverage::kNonRattler, locked);
    const ContactCensus live = contactCensus(first, second, states, 8, o);
    const ContactCensus stored = censusFromCounts(live.by, o);
    for (int a = 0; a < kZAverages; ++a) {
      EXPECT_EQ(stored.by[a].particles, live.by[a].particles);
      EXPECT_DOUBLE_EQ(stored.by[a].chi, live.by[a].chi);
    }
    EXPECT_DOUBLE_EQ(stored.chi, live.chi);
    EXPECT_DOUBLE_EQ(stored.activation, live.activation);
  }
}

TEST(Analyzer, ZAverageNamesRoundTripAndBadOnesAreInputErrors) {
  for (int a = 0; a < kZAverages; ++a) EXPECT_EQ(static_cast<int>(zAverageOf(zAverageName(static_cast<ZAverage>(a)))), a);
  EXPECT_THROW(zAverageOf("rattlers"), InputError);
}

TEST(Analyzer, NoContactsGivesZeros) {
  const ContactCensus c = contactCensus({0, 1}, {1, 2}, {0, 0}, 4, optionsFor(2, ZAverage::kNonRattler));
  EXPECT_EQ(c.contacts, 0);
  EXPECT_EQ(c.chi, 0.0);
  EXPECT_EQ(c.activation, 0.0);
  EXPECT_EQ(c.slidingFraction, 0.0);
  EXPECT_EQ(c.by[static_cast<int>(ZAverage::kNonRattler)].particles, 0);
}

// The 3D path: a 3D scene's weights are alpha = 1/6 and beta = 1/Z_J(mu) from the table's 3D rows, and a
// hand-made 3D network (a tetrahedron of locked contacts, one sliding contact to a fifth sphere, a
// frictionless pair apart) gives the counts of each average and chi with those weights.
TEST(Analyzer, ThreeDimensionalWeightsAndCensus) {
  const ChiWeights w1 = chiWeightsOf(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "contact.mu=1.0"}));
  EXPECT_DOUBLE_EQ(w1.alpha, 1.0 / 6);
  EXPECT_DOUBLE_EQ(w1.beta, 1 / 4.15);
  const ChiWeights w3 = chiWeightsOf(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "contact.mu=0.3"}));
  EXPECT_DOUBLE_EQ(w3.beta, 1 / 4.5);
  const ChiWeights w0 = chiWeightsOf(sceneFromOverrides({"system.dimension=3", "system.phi=0.5", "contact.mu=0.0"}));
  EXPECT_DOUBLE_EQ(w0.beta, 1.0 / 6);
  // spheres 0-3 a tetrahedron (6 locked), 3-4 sliding, 5-6 frictionless; 7 touches nothing
  const std::vector<int> first = {0, 0, 0, 1, 1, 2, 3, 5}, second = {1, 2, 3, 2, 3, 3, 4, 6};
  const std::vector<int> states = {2, 2, 2, 2, 2, 2, 3, 1};
  const CensusOptions o{w1, false, ZAverage::kNonRattler, 2};
  const ContactCensus c = contactCensus(first, second, states, 8, o);
  const ZCounts& all = c.by[static_cast<int>(ZAverage::kAll)];
  EXPECT_EQ(all.particles, 8);
  EXPECT_DOUBLE_EQ(all.ZL, 12.0 / 8);
  EXPECT_DOUBLE_EQ(all.ZNL, 4.0 / 8);
  const ZCounts& touching = c.by[static_cast<int>(ZAverage::kContacting)];
  EXPECT_EQ(touching.particles, 7);
  EXPECT_DOUBLE_EQ(touching.Z, 16.0 / 7);
  // non-rattlers: 4 (one contact) and the pair 5-6 go; the tetrahedron stays, Z = 3, all locked
  EXPECT_EQ(c.by[static_cast<int>(ZAverage::kNonRattler)].particles, 4);
  EXPECT_DOUBLE_EQ(c.Z, 3.0);
  EXPECT_DOUBLE_EQ(c.ZL, 3.0);
  EXPECT_DOUBLE_EQ(c.ZNL, 0.0);
  EXPECT_DOUBLE_EQ(c.chi, 3.0 / 4.15);
  EXPECT_DOUBLE_EQ(c.activation, 1.0);
}

// LF_DEM's output labels (analysis.labels = "lfdem_output"): a sliding contact is relabelled by applying the
// law once more to its capped spring force, |f_t|^2 > cap^2 staying sliding; locked and frictionless
// contacts keep their labels; the critical-load cap mu (F_n - F0) and the Coulomb cap mu F_n both.
TEST(Analyzer, LfdemOutputLabelsReapplyTheLawToTheCappedForce) {
  friction::Parameters clm;
  clm.cap = friction::Cap::kMuFnMinusF0;
  clm.mu = 0.5;
  const double fn = 3.0, cap = 0.5 * (fn - 1.0);
  const Vec3 dir(0.6, 0.0, 0.8);
  // exactly at the cap, just above, just below, and a locked and a frictionless contact
  const std::vector<int> state = {3, 3, 3, 2, 1};
  const std::vector<double> force = {fn, fn, fn, fn, 0.5};
  const std::vector<Vec3> ft = {cap * dir, cap * (1 + 1e-15) * dir, cap * (1 - 1e-15) * dir, 0.1 * dir, Vec3::Zero()};
  const std::vector<int> out = lfdemOutputStates(state, force, ft, clm);
  EXPECT_EQ(out[0], (ft[0].squaredNorm() > cap * cap ? 3 : 2));  // round-off decides
  EXPECT_EQ(out[1], 3);
  EXPECT_EQ(out[2], 2);
  EXPECT_EQ(out[3], 2);
  EXPECT_EQ(out[4], 1);
  friction::Parameters coulomb = clm;
  coulomb.law = friction::Law::kCoulomb;
  EXPECT_EQ(friction::reappliedState(coulomb, 0.5 * fn * (1 - 1e-12) * dir, fn), 2);  // cap mu F_n: under it
  EXPECT_EQ(friction::reappliedState(clm, Vec3::Zero(), 0.9), 1);                     // below F0: frictionless
  EXPECT_EQ(contactLabelsOf("law"), ContactLabels::kLaw);
  EXPECT_EQ(contactLabelsOf("lfdem_output"), ContactLabels::kLfdemOutput);
  EXPECT_THROW(contactLabelsOf("lfdem"), InputError);
}
