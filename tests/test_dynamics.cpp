// The velocity evaluation: stress-control identity, the rate-control round trip, the dilute limit, and
// two spheres squeezed together at the rate the lubrication resistance gives.
#include <cmath>
#include <gtest/gtest.h>

#include "engine/physics/dynamics.h"
#include "fixtures.h"

using namespace thicket;
using thicket::fixture::squeezedPacking;

namespace {

template <int D>
void stressControlRoundTrip(const Packing& p, const Model& m) {
  Dynamics<D> dyn(p, m, makeCholmodSolver(), 0.3);
  const double target = 10.0 / (6 * M_PI);
  const Evaluation s = dyn.evaluate(FlowControl{true, target, 0});
  ASSERT_TRUE(s.ok) << s.failure;
  EXPECT_GT(std::abs(s.shearRate), 0);  // a squeezed packing may push back (negative rate): fine here
  EXPECT_NEAR(s.stress(0, 2), target, 1e-12 * target);
  const Evaluation r = dyn.evaluate(FlowControl{false, 0, s.shearRate});
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.stress(0, 2), target, 1e-12 * target);
  EXPECT_NEAR(r.shearRate, s.shearRate, 0.0);
}

Packing twoSpheres(double gap, int dimension) {
  Packing p;
  p.dimension = dimension;
  p.box = Box{30.0, dimension == 2 ? 0.0 : 30.0, 30.0, 0.0};
  const double y = dimension == 2 ? 0.0 : 15.0;
  p.position = {Vec3(10.0, y, 15.0), Vec3(12.0 + gap, y, 15.0)};
  p.radius = {1.0, 1.0};
  return p;
}

// Closing speed of two unit spheres pushed together by +-F along the line of centres.
template <int D>
double closingSpeed(double gap, double force) {
  Model m;
  Dynamics<D> dyn(twoSpheres(gap, D == 3 ? 2 : 3), m, makeCholmodSolver(), 0.0);
  dyn.assemble();
  EXPECT_TRUE(dyn.factorize());
  std::vector<double> rhs(2 * D, 0.0), x;
  rhs[0] = force;   // +x on particle 0 (towards 1)
  rhs[D] = -force;  // -x on particle 1
  dyn.solve(rhs, x, 1);
  return x[0] - x[D];
}

}  // namespace

TEST(Dynamics, StressControlIdentity2D) {
  stressControlRoundTrip<3>(squeezedPacking(2, 100, 0.75, 0.985), Model{});
}

TEST(Dynamics, StressControlIdentity3D) {
  stressControlRoundTrip<6>(squeezedPacking(3, 100, 0.5, 0.985), Model{});
}

TEST(Dynamics, StressControlIdentityLfdemSwitches) {
  Model m;
  m.einstein = false;
  m.rotationalYH = false;
  m.relaxationTime = -1;
  stressControlRoundTrip<6>(squeezedPacking(3, 80, 0.55, 0.985), m);
  m.lubrication = LubricationModel::kNormal;
  stressControlRoundTrip<3>(squeezedPacking(2, 100, 0.75, 0.985), m);
}

// Between records the stress controller asks for the x z entries alone (evaluate(flow, false)), from the
// linear functional of the solution built before the solve, from which the shear rate always comes: the
// same shear rate, and the same x z stress to round-off as the whole tensor gives, with lubrication, dashpots, friction, implicit springs and LF_DEM's switches;
// the other entries are left zero.
template <int D>
void shearOnlyMatchesFull(const Packing& p, const Model& m, double springDt) {
  Dynamics<D> full(p, m, makeCholmodSolver(), 0.3), shear(p, m, makeCholmodSolver(), 0.3);
  if (springDt > 0) {
    full.setSpringStep(springDt);
    shear.setSpringStep(springDt);
  }
  const FlowControl flow{true, 10.0 / (6 * M_PI), 0};
  const Evaluation a = full.evaluate(flow), b = shear.evaluate(flow, false);
  ASSERT_TRUE(a.ok && b.ok);
  auto near = [](double x, double y, double scale) { EXPECT_NEAR(x, y, 1e-12 * std::abs(scale)); };
  EXPECT_EQ(a.shearRate, b.shearRate);  // from the functional at every evaluation
  near(a.stress(0, 2), b.stress(0, 2), a.stress(0, 2));
  const double s0 = std::abs(a.parts.hydro.S0(0, 2)) + std::abs(a.parts.contact.S0(0, 2));
  const double s1 = std::abs(a.parts.hydro.S1(0, 2)) + std::abs(a.parts.contact.S1(0, 2));
  near(a.split.S0(0, 2), b.split.S0(0, 2), s0);
  near(a.split.S1(0, 2), b.split.S1(0, 2), s1);
  for (auto part : {&StressParts::hydro, &StressParts::contact, &StressParts::repulsion}) {
    near((a.parts.*part).S0(0, 2), (b.parts.*part).S0(0, 2), s0);
    near((a.parts.*part).S1(0, 2), (b.parts.*part).S1(0, 2), s1);
  }
  near(a.parts.solvent1(0, 2), b.parts.solvent1(0, 2), a.parts.solvent1(0, 2));
  EXPECT_NE(a.parts.contact.S0(0, 2), 0.0);  // the packing is squeezed: contacts carry stress
  EXPECT_NE(a.parts.hydro.S0(0, 2), 0.0);
  EXPECT_NE(a.stress(0, 0), 0.0);
  EXPECT_EQ(b.stress(0, 0), 0.0);
  EXPECT_EQ(b.split.S0(1, 1), 0.0);
}

TEST(Dynamics, ShearOnlyStressIsTheFullTensorsShearEntry) {
  Model frictional;
  frictional.friction = true;
  frictional.frictionLaw.mu = 1.0;
  frictional.frictionLaw.kt = 0.5 * frictional.kn;
  Model lfdem = frictional;
  lfdem.rotationalYH = false;
  lfdem.einstein = false;
  Model repulsive = frictional;  // the repulsive-force model (docs/physics.md §3.7)
  repulsive.frictionLaw.law = friction::Law::kCoulomb;
  repulsive.repulsion.force = 2.0;
  for (const Model& m : {Model{}, frictional, lfdem, repulsive}) {
    shearOnlyMatchesFull<3>(squeezedPacking(2, 100, 0.75, 0.985), m, 0.0);
    shearOnlyMatchesFull<6>(squeezedPacking(3, 80, 0.55, 0.985), m, 0.0);
  }
  shearOnlyMatchesFull<3>(squeezedPacking(2, 100, 0.75, 0.985), frictional, 1e-3);  // implicit springs
  Model normal;
  normal.lubrication = LubricationModel::kNormal;
  shearOnlyMatchesFull<3>(squeezedPacking(2, 100, 0.75, 0.985), normal, 0.0);
}

TEST(Dynamics, DiluteLimitIsTheSolvent) {
  for (bool einstein : {false, true}) {
    Model m;
    m.einstein = einstein;
    for (int dim : {2, 3}) {
      Packing p = twoSpheres(20.0, dim);  // far apart: no pair in range
      const double phi = p.fraction();
      const double expected = einstein ? 1.0 + 2.5 * phi : 1.0;
      Evaluation e;
      if (dim == 2) {
        Dynamics<3> d(p, m, makeCholmodSolver(), 0.0);
        EXPECT_EQ(d.pairs().size(), 0);
        e = d.evaluate(FlowControl{true, 3.0 / (6 * M_PI), 0});
      } else {
        Dynamics<6> d(p, m, makeCholmodSolver(), 0.0);
        e = d.evaluate(FlowControl{true, 3.0 / (6 * M_PI), 0});
      }
      ASSERT_TRUE(e.ok);
      EXPECT_NEAR(6 * M_PI * e.stress(0, 2) / e.shearRate, expected, 1e-12);
      EXPECT_NEAR(e.maxSpeed, 0.0, 1e-15);
    }
  }
}

// Squeeze: closing speed v = 2F / (a + 2 XA11 f_X) with XA11 = 1/4, f_X = 1/(h + delta) (docs/physics.md §2.2-§2.5),
// and the gap, integrated in time, closes as t(h) = [(h0 - h) + (1/2) ln((h0 + delta)/(h + delta))] / (2F).
TEST(Dynamics, TwoSpheresSqueezeAtTheLubricationRate) {
  const double F = 0.7, delta = 1e-3;
  for (double h : {0.4, 0.1, 0.01, 0.001}) {
    const double expected = 2 * F / (1.0 + 0.5 / (h + delta));
    EXPECT_NEAR(closingSpeed<3>(h, F), expected, 1e-12 * expected) << "2D, gap " << h;
    EXPECT_NEAR(closingSpeed<6>(h, F), expected, 1e-12 * expected) << "3D, gap " << h;
  }
  // time to close from h0 to h1 with the engine's speed, midpoint rule in h
  const double h0 = 0.2, h1 = 0.005;
  const int steps = 400;
  double t = 0;
  for (int k = 0; k < steps; ++k) {
    const double ha = h0 + (h1 - h0) * k / steps, hb = h0 + (h1 - h0) * (k + 1) / steps;
    t += (ha - hb) / closingSpeed<3>(0.5 * (ha + hb), F);
  }
  const double exact = ((h0 - h1) + 0.5 * std::log((h0 + delta) / (h1 + delta))) / (2 * F);
  EXPECT_NEAR(t, exact, 1e-3 * exact);
}

TEST(Dynamics, FailedFactorisationIsReported) {
  Model m;
  m.drag = 1.0;
  Packing p = twoSpheres(0.1, 2);
  Dynamics<3> d(p, m, makeCholmodSolver(), 0.0);
  const Evaluation ok = d.evaluate(FlowControl{true, 1.0, 0});
  EXPECT_TRUE(ok.ok);
  m.drag = -5.0;  // not positive definite
  Dynamics<3> bad(p, m, makeCholmodSolver(), 0.0);
  const Evaluation e = bad.evaluate(FlowControl{true, 1.0, 0});
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.failure.find("factorisation"), std::string::npos);
  EXPECT_EQ(e.failureKind, EvaluationFailure::kFactorisation);
}

// The guard of: a non-finite force (here a NaN stiffness on an overlapping pair) fails the
// evaluation before the solve, with the reason, so the run loop stops with status 2.
TEST(Dynamics, NonFiniteForceIsReported) {
  Model m;
  Packing p = twoSpheres(-0.01, 2);  // overlapping: a contact force
  Dynamics<3> d(p, m, makeCholmodSolver(), 0.0);
  EXPECT_TRUE(d.evaluate(FlowControl{true, 1.0, 0}).ok);
  d.setStiffness(std::nan(""), 0.5);
  d.advance(1e-6, 1.0);  // the pairs take the stiffness at their next update
  const Evaluation e = d.evaluate(FlowControl{true, 1.0, 0});
  EXPECT_FALSE(e.ok);
  EXPECT_NE(e.failure.find("non-finite force"), std::string::npos) << e.failure;
  EXPECT_EQ(e.failureKind, EvaluationFailure::kNonFinite);
}

// Lubrication range (docs/physics.md §2.1): xi < xi_max for 0.5 < a_i/a_j < 2, else r < a_i + a_j + xi_max min(a).
TEST(Dynamics, LubricationRangeOfVeryUnequalPairs) {
  for (auto [aj, xi, lubricated] : {std::tuple{1.4, 0.45, true}, {2.5, 0.45, false}, {2.5, 0.25, true}}) {
    Packing p;
    p.dimension = 2;
    p.box = Box{40.0, 0.0, 40.0, 0.0};
    const double abar = 0.5 * (1.0 + aj);
    p.position = {Vec3(10, 0, 20), Vec3(10 + (2 + xi) * abar, 0, 20)};
    p.radius = {1.0, aj};
    Dynamics<3> d(p, Model{}, makeCholmodSolver(), 0.0);
    ASSERT_EQ(d.pairs().size(), 1);
    EXPECT_EQ(d.pairs().kind[0] == PairKind::kLubrication, lubricated) << "a_j = " << aj << ", xi = " << xi;
  }
}
