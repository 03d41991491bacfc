// The analyzer on hand-built contact sets, and the jamming table (analysis.md §1-§2).
#include <gtest/gtest.h>

#include "engine/analyzer.h"
#include "engine/packing_io.h"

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

TEST(Analyzer, CensusOnAHandBuiltContactSet) {
  // states of listed pairs: 0 = near pair, not a contact
  const std::vector<int> states = {0, 1, 1, 2, 3, 2, 0};
  for (int d : {2, 3}) {
    const ChiWeights w{1.0 / (2 * d), d == 2 ? 1 / 3.1 : 1 / 4.15};
    const ContactCensus c = contactCensus(states, 10, w, false);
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
    const ContactCensus s = contactCensus(states, 10, w, true);  // sliding counted as locked
    EXPECT_DOUBLE_EQ(s.ZL, 0.6);
    EXPECT_DOUBLE_EQ(s.ZNL, 0.4);
    EXPECT_DOUBLE_EQ(s.chi, w.alpha * 0.4 + w.beta * 0.6);
    EXPECT_DOUBLE_EQ(s.slidingFraction, 0.2);
  }
}

TEST(Analyzer, NoContactsGivesZeros) {
  const ContactCensus c = contactCensus({0, 0}, 4, ChiWeights{}, false);
  EXPECT_EQ(c.contacts, 0);
  EXPECT_EQ(c.chi, 0.0);
  EXPECT_EQ(c.activation, 0.0);
  EXPECT_EQ(c.slidingFraction, 0.0);
}
