// Rolling friction (kernels/rolling.h, docs/physics.md §3.8): the rolling velocity and the law against values
// by hand under both caps, the torques' signs, the pair kernel's stretch, the census and the keys.
#include <cmath>
#include <gtest/gtest.h>

#include "engine/analysis/analyzer.h"
#include "engine/config/config.h"
#include "engine/core/errors.h"
#include "fixtures.h"

using namespace thicket;

namespace {

rolling::Parameters rollingOf(double mu, rolling::Cap cap, double kr = 1000.0) { return {mu, kr, cap}; }

friction::Parameters lawOf(friction::Law law) {
  friction::Parameters f;
  f.law = law;
  f.cap = friction::Cap::kMuFnMinusF0;
  f.mu = 1.0;
  f.kt = 500.0;
  f.f0 = 1.0;
  return f;
}

}  // namespace

// v_r = 2 a_i a_j/(a_i + a_j) (W_j - W_i) x n: for n = x, W_j = w y, W_i = 0 it is -2 a_ij w z.
TEST(Rolling, VelocityByHand) {
  const Vec3 v = rolling::rollingVelocity(Vec3::UnitX(), 1.0, 1.4, Vec3::Zero(), Vec3(0, 0.3, 0));
  const double aij = 1.4 / 2.4;
  EXPECT_NEAR(v.x(), 0.0, 1e-15);
  EXPECT_NEAR(v.y(), 0.0, 1e-15);
  EXPECT_NEAR(v.z(), -2 * aij * 0.3, 1e-15);
  // the same spin on both: no rolling
  EXPECT_NEAR(rolling::rollingVelocity(Vec3::UnitX(), 1.0, 1.4, Vec3(0, 2, 0), Vec3(0, 2, 0)).norm(), 0.0, 1e-15);
}

// The spring kr abar xi_r, capped at mu_r times the sliding cap's load ("load") or, LF_DEM's, at mu_r F_n
// under the Coulomb law and not at all under the critical load law ("lfdem").
TEST(Rolling, LawUnderBothCaps) {
  const double abar = 1.2, fn = 11.0;
  const Vec3 xi(0.0, 0.0, 0.01);  // |k xi| = 1000 * 1.2 * 0.01 = 12
  const friction::Parameters clm = lawOf(friction::Law::kCriticalLoad), coulomb = lawOf(friction::Law::kCoulomb);
  // "load" under the critical load model with LF_DEM's cap: mu_r (F_n - F0) = 0.5 * 10 = 5 < 12: scaled to 5
  rolling::Result r = rolling::rollingLaw(rollingOf(0.5, rolling::Cap::kLoad), clm, xi, abar, fn, contact::kLocked);
  EXPECT_EQ(r.state, rolling::kRollingSliding);
  EXPECT_NEAR(r.force.norm(), 5.0, 1e-12);
  EXPECT_NEAR(r.stretch.z(), 5.0 / 1200.0, 1e-15);
  // below the cap: the spring as it is
  r = rolling::rollingLaw(rollingOf(2.0, rolling::Cap::kLoad), clm, xi, abar, fn, contact::kSliding);
  EXPECT_EQ(r.state, rolling::kRollingLocked);
  EXPECT_NEAR(r.force.z(), 12.0, 1e-12);
  // "lfdem": uncapped under the critical load law, mu_r F_n = 5.5 under the Coulomb law
  r = rolling::rollingLaw(rollingOf(0.5, rolling::Cap::kLfdem), clm, xi, abar, fn, contact::kLocked);
  EXPECT_EQ(r.state, rolling::kRollingLocked);
  EXPECT_NEAR(r.force.z(), 12.0, 1e-12);
  r = rolling::rollingLaw(rollingOf(0.5, rolling::Cap::kLfdem), coulomb, xi, abar, fn, contact::kLocked);
  EXPECT_EQ(r.state, rolling::kRollingSliding);
  EXPECT_NEAR(r.force.norm(), 5.5, 1e-12);
  // a frictionless contact: no rolling force; "load" clears the stretch, "lfdem" keeps it (LF_DEM)
  r = rolling::rollingLaw(rollingOf(0.5, rolling::Cap::kLoad), clm, xi, abar, 0.5, contact::kFrictionless);
  EXPECT_EQ(r.state, rolling::kNotRolling);
  EXPECT_EQ(r.force.norm(), 0.0);
  EXPECT_EQ(r.stretch.norm(), 0.0);
  r = rolling::rollingLaw(rollingOf(0.5, rolling::Cap::kLfdem), clm, xi, abar, 0.5, contact::kFrictionless);
  EXPECT_EQ(r.force.norm(), 0.0);
  EXPECT_EQ(r.stretch, xi);
}

// The torques resist the relative rolling: j spinning about +y on i (n = x) gets a torque about -y, and i one
// about +y (T_i = a_i n x F_r, T_j = -a_j n x F_r).
TEST(Rolling, TorquesResistTheRelativeRolling) {
  const Vec3 n = Vec3::UnitX();
  const Vec3 xi = rolling::rollingVelocity(n, 1.0, 1.0, Vec3::Zero(), Vec3(0, 1, 0)) * 1e-3;
  const rolling::Result r = rolling::rollingLaw(rollingOf(10.0, rolling::Cap::kLoad), lawOf(friction::Law::kCoulomb),
                                                xi, 1.0, 100.0, contact::kLocked);
  Vec3 ti, tj;
  rolling::rollingTorques(n, 1.0, 1.4, r.force, ti, tj);
  EXPECT_GT(ti.y(), 0.0);
  EXPECT_LT(tj.y(), 0.0);
  EXPECT_NEAR(tj.y(), -1.4 * ti.y(), 1e-15);
}

// The pair kernel tracks a rolling stretch on contacts only when mu_r > 0, and not at all otherwise.
TEST(Rolling, PairKernelTracksItOnlyWhenOn) {
  const Packing p = fixture::squeezedPacking(2, 100, 0.75, 0.985);
  Model m;
  m.friction = true;
  m.frictionLaw.mu = 1.0;
  m.frictionLaw.kt = 0.5 * m.kn;
  const PairSet off = fixture::pairSetFor(p, m);
  EXPECT_TRUE(off.rollingStretch.empty() && off.rolling.empty() && off.rollingState.empty());
  m.rolling = rollingOf(0.1, rolling::Cap::kLoad);
  PairSet on = fixture::pairSetFor(p, m);
  ASSERT_EQ(on.rollingStretch.size(), static_cast<std::size_t>(on.size()));
  // one step of spin on every particle: contacts in a frictional state get a stretch v_r dt, others none
  std::vector<Vec3> U(p.size(), Vec3::Zero()), W(p.size(), Vec3::Zero());
  for (int i = 0; i < p.size(); ++i) W[i] = Vec3(0, 0.01 * (i % 7), 0);
  const PairMotion motion{&U, &W, 0.0, 1e-3, nullptr};
  const std::vector<int> before = on.state;
  updatePairs(on, p.box, p.position, p.radius, m, &motion);
  int tracked = 0;
  for (int k = 0; k < on.size(); ++k) {
    if (before[k] == contact::kNone || on.kind[k] != PairKind::kContact) {
      EXPECT_EQ(on.rollingStretch[k].norm(), 0.0);
      continue;
    }
    const int i = on.list.first[k], j = on.list.second[k];
    const Vec3 expected = rolling::rollingVelocity(on.normal[k], p.radius[i], p.radius[j], W[i], W[j]) * 1e-3;
    if (on.state[k] >= contact::kLocked && on.rollingState[k] == rolling::kRollingLocked) {
      EXPECT_LT((on.rollingStretch[k] - expected).norm(), 1e-15);
      ++tracked;
    }
  }
  EXPECT_GT(tracked, 0);
}

// The census counts rolling states; chi gains gamma Z_RL only when analysis.rolling_weight asks for it.
TEST(Rolling, CensusCountsRollingStatesAndChiTakesThemOnRequest) {
  const std::vector<int> first{0, 1, 2, 0}, second{1, 2, 3, 3}, state{2, 2, 3, 1};
  const std::vector<int> roll{1, 2, 1, 0};
  CensusOptions o;
  o.average = ZAverage::kAll;
  const ContactCensus plain = contactCensus(first, second, state, 4, o);
  const ContactCensus c = contactCensus(first, second, state, 4, o, &roll);
  EXPECT_EQ(c.rollingLocked, 2);
  EXPECT_EQ(c.rollingSliding, 1);
  EXPECT_DOUBLE_EQ(c.ZRL, 2.0 * 2 / 4);
  EXPECT_EQ(c.chi, plain.chi);  // unchanged without a weight
  o.weights.rolling = 0.2;
  const ContactCensus w = contactCensus(first, second, state, 4, o, &roll);
  EXPECT_DOUBLE_EQ(w.chi, plain.chi + 0.2 * 1.0);
  EXPECT_DOUBLE_EQ(censusFromCounts(w.by, o).chi, w.chi);  // a stored run's counts give the same
}

// contact.mu_rolling (0: off), contact.kr_ratio (0.5), contact.rolling_cap (resolved: "lfdem" with the lfdem
// preset, else "load"); mu_rolling needs mu > 0.
TEST(Rolling, Keys) {
  const Scene plain = sceneFromOverrides({});
  EXPECT_EQ(plain.rolling.mu, 0.0);
  EXPECT_EQ(plain.kr_ratio, 0.5);
  EXPECT_EQ(plain.rolling.cap, rolling::Cap::kLoad);
  EXPECT_EQ(sceneFromOverrides({"model.preset=\"lfdem\""}).rolling.cap, rolling::Cap::kLfdem);
  EXPECT_EQ(sceneFromOverrides({"model.preset=\"lfdem\"", "contact.rolling_cap=\"load\""}).rolling.cap,
            rolling::Cap::kLoad);
  EXPECT_EQ(sceneFromOverrides({"contact.mu_rolling=0.1"}).rolling.mu, 0.1);
  EXPECT_THROW(sceneFromOverrides({"contact.mu=0", "contact.mu_rolling=0.1"}), InputError);
  EXPECT_THROW(sceneFromOverrides({"contact.kr_ratio=0"}), InputError);
}
