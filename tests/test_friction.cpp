// Friction kernels and contact dynamics: the critical load switch, the Coulomb cap, the tangent-plane
// stretch, rigid rotation, Newton's third law and torque balance, the overlap relaxation time, and
// contact history across rebuilds and the sheared boundary.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "engine/config/config.h"
#include "engine/physics/dynamics.h"
#include "engine/packing/packing_generator.h"
#include "kernels/friction.h"

using namespace thicket;

namespace {

friction::Parameters law(friction::Cap cap = friction::Cap::kMuFn, double mu = 1.0) {
  friction::Parameters p;
  p.cap = cap;
  p.mu = mu;
  p.kt = 1000.0;
  p.f0 = 1.0;
  return p;
}

Model frictionalModel(double kn = 2000.0) {
  Model m;
  m.kn = kn;
  m.friction = true;
  m.frictionLaw = law();
  m.frictionLaw.kt = 0.5 * kn;
  return m;
}

Packing pair2D(const Vec3& xi, const Vec3& xj, double lx = 30.0, double lz = 30.0, double offset = 0.0) {
  Packing p;
  p.dimension = 2;
  p.box = Box{lx, 0.0, lz, offset};
  p.position = {xi, xj};
  p.radius = {1.0, 1.0};
  for (auto& x : p.position) p.box.wrap(x);
  return p;
}

}  // namespace

TEST(Friction, CriticalLoadSwitchesAtF0) {
  const Vec3 n = Vec3::UnitX(), stretch(0.0, 0.0, 1e-5);
  const auto below = friction::frictionLaw(law(), stretch, n, 1.0, 1.0 - 1e-9);
  EXPECT_EQ(below.state, contact::kFrictionless);
  EXPECT_EQ(below.stretch.norm(), 0.0);  // the stretch is forgotten below F0
  const auto at = friction::frictionLaw(law(), stretch, n, 1.0, 1.0);
  EXPECT_EQ(at.state, contact::kLocked);
  EXPECT_NEAR(at.force.z(), 1000.0 * 1e-5, 1e-15);
  // the LF_DEM cap is zero at F0, so any stretch slides there
  const auto lf = friction::frictionLaw(law(friction::Cap::kMuFnMinusF0), stretch, n, 1.0, 1.0);
  EXPECT_EQ(lf.state, contact::kSliding);
  EXPECT_NEAR(lf.force.norm(), 0.0, 1e-15);
}

TEST(Friction, SlidingForceEqualsTheCap) {
  const Vec3 n = Vec3(1.0, 0.0, 1.0).normalized(), stretch(-0.3, 0.0, 0.3);
  for (double mu : {0.1, 0.5, 1.0}) {
    const double fn = 7.0, abar = 1.2;
    const auto paper = friction::frictionLaw(law(friction::Cap::kMuFn, mu), stretch, n, abar, fn);
    EXPECT_EQ(paper.state, contact::kSliding);
    EXPECT_NEAR(paper.force.norm(), mu * fn, 1e-12);
    EXPECT_NEAR((paper.force - 1000.0 * abar * paper.stretch).norm(), 0.0, 1e-12);  // rescaled stretch
    const auto lfdem = friction::frictionLaw(law(friction::Cap::kMuFnMinusF0, mu), stretch, n, abar, fn);
    EXPECT_NEAR(lfdem.force.norm(), mu * (fn - 1.0), 1e-12);
  }
  friction::Parameters coulomb = law();
  coulomb.law = friction::Law::kCoulomb;
  EXPECT_EQ(friction::frictionLaw(coulomb, Vec3(0, 0, 1e-6), Vec3::UnitX(), 1.0, 0.5).state, contact::kLocked);
}

TEST(Friction, StretchStaysInTheTangentPlaneWhenThePairRotates) {
  Vec3 stretch(0.0, 0.0, 1e-3);
  for (int k = 1; k <= 20; ++k) {
    const double angle = 0.05 * k;
    const Vec3 n(std::cos(angle), 0.0, std::sin(angle));
    const auto r = friction::frictionLaw(law(), stretch, n, 1.0, 50.0);
    EXPECT_NEAR(r.stretch.dot(n), 0.0, 1e-15);
    EXPECT_NEAR(r.force.dot(n), 0.0, 1e-12);
    stretch = r.stretch;
  }
}

TEST(Friction, RigidRotationOfAStickingPairCarriesNoSlidingVelocity) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g;
  for (int t = 0; t < 100; ++t) {
    const double ai = 1.0, aj = 1.4, r = 2.38;  // slightly overlapping
    const Vec3 n = Vec3(g(rng), g(rng), g(rng)).normalized();
    const Vec3 xi(g(rng), g(rng), g(rng)), xj = xi + r * n, c(g(rng), g(rng), g(rng));
    const Vec3 w(g(rng), g(rng), g(rng)), v0(g(rng), g(rng), g(rng));
    const Vec3 ui = v0 + w.cross(xi - c), uj = v0 + w.cross(xj - c);
    // rigid motion: the contact points move together only for touching spheres; the overlap leaves a
    // tangential mismatch (r - ai - aj) w x n, which is zero at contact
    const Vec3 vt = friction::slidingVelocity(n, ai, aj, ui, w, uj, w);
    const Vec3 mismatch = (r - ai - aj) * w.cross(n);
    EXPECT_LT((vt - (mismatch - mismatch.dot(n) * n)).norm(), 1e-12 * (1 + w.norm()));
    const Vec3 vtTouching = friction::slidingVelocity(n, ai, aj, ui, w, v0 + w.cross(xi + (ai + aj) * n - c), w);
    EXPECT_LT(vtTouching.norm(), 1e-12 * (1 + w.norm()));
  }
}

TEST(Friction, NewtonsThirdLawAndTorqueBalance) {
  const double ai = 1.0, aj = 1.4, r = 2.35;
  const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized(), xi(1.0, 2.0, 3.0), xj = xi + r * n;
  const auto t = friction::frictionLaw(law(), Vec3(0.01, 0.02, -0.005), n, 1.2, 30.0);
  Vec3 Ti, Tj;
  friction::contactTorques(n, ai, aj, t.force, Ti, Tj);
  const Vec3 Fi = -30.0 * n + t.force, Fj = -Fi;
  EXPECT_NEAR((Fi + Fj).norm(), 0.0, 1e-15);
  // forces at the contact point: angular momentum balances up to the overlap lever (ai + aj - r)
  const Vec3 total = xi.cross(Fi) + xj.cross(Fj) + Ti + Tj;
  EXPECT_LT((total - (ai + aj - r) * n.cross(t.force)).norm(), 1e-12);
}

// Two pressed unit spheres with no flow: the overlap relaxes with tau = t_r + 1/(2 kn) (docs/physics.md §7);
// an Euler step of dt multiplies it by exactly (1 - dt/tau).
TEST(Friction, OverlapRelaxationTime) {
  for (double tr : {1e-3, 1e-4}) {
    Model m = frictionalModel(2000.0);
    m.relaxationTime = tr;
    const double tau = tr + 1.0 / (2 * m.kn), delta0 = 0.01;
    Dynamics<3> d(pair2D(Vec3(10, 0, 15), Vec3(12 - delta0, 0, 15)), m, makeCholmodSolver(), 0.0);
    const double dt = tau / 100;
    double overlap = delta0;
    for (int k = 0; k < 100; ++k) {
      const Evaluation e = d.evaluate(FlowControl{false, 0, 0.0});
      ASSERT_TRUE(e.ok);
      d.advance(dt, 0.0);
      overlap *= 1 - dt / tau;
    }
    EXPECT_NEAR(-d.pairs().gap[0], overlap, 1e-9);
    EXPECT_NEAR(-d.pairs().gap[0], delta0 * std::exp(-1.0), 0.01 * delta0 * std::exp(-1.0));
  }
}

// contact.springs = "implicit" (kernels/contact.h): the spring step's 12x12 block is the exact linearisation
// of the springs over dt. R u = -(F_i, T_i, F_j, T_j) with F_i = c_n (n.(U_j - U_i)) n + c_t v_t (v_t the
// contact-point sliding velocity), F_j = -F_i, T = a n x F_i; dashpotForceOnI with its scalars gives the same
// F_i; the block is symmetric positive semi-definite; the monolayer block is its in-plane part.
TEST(Friction, ImplicitSpringBlockIsTheLinearisedSpring) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g;
  auto vec = [&] { return Vec3(g(rng), g(rng), g(rng)); };
  for (int trial = 0; trial < 20; ++trial) {
    const bool monolayer = trial % 2 == 1;
    Vec3 n = vec();
    if (monolayer) n.y() = 0;
    n.normalize();
    const double ai = 0.8 + 0.6 * u01(rng), aj = 0.8 + 0.6 * u01(rng);
    const contact::SpringStep k{1 + 9 * u01(rng), trial % 5 == 0 ? 0.0 : 1 + 4 * u01(rng)};
    const lub::ResistanceScalars r = contact::springStepResistance(k, ai, aj);
    Eigen::Matrix<double, 12, 12> R;
    for (int al = 0; al < 2; ++al)
      for (int be = 0; be < 2; ++be) R.block<6, 6>(6 * al, 6 * be) = lub::subBlock6(r, n, al, be);
    Vec3 Ui = vec(), Wi = vec(), Uj = vec(), Wj = vec();
    if (monolayer) {
      Ui.y() = Uj.y() = 0;
      Wi.x() = Wi.z() = Wj.x() = Wj.z() = 0;
    }
    Eigen::Matrix<double, 12, 1> x;
    x << Ui, Wi, Uj, Wj;
    const Vec3 Fi = k.cn * n.dot(Uj - Ui) * n + k.ct * friction::slidingVelocity(n, ai, aj, Ui, Wi, Uj, Wj);
    Eigen::Matrix<double, 12, 1> f;
    f << Fi, ai * n.cross(Fi), -Fi, aj * n.cross(Fi);
    const double scale = (k.cn + k.ct) * x.norm();
    EXPECT_LT((R * x + f).norm(), 1e-12 * scale) << "trial " << trial;
    EXPECT_LT((contact::dashpotForceOnI(r, n, Ui, Wi, Uj, Wj) - Fi).norm(), 1e-12 * scale);
    EXPECT_LT((R - R.transpose()).cwiseAbs().maxCoeff(), 1e-14 * (k.cn + k.ct));
    using Solver = Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>;
    EXPECT_GT(Solver(R).eigenvalues().minCoeff(), -1e-12 * (k.cn + k.ct));
    if (monolayer) {  // (u_x, u_z, omega_y) of each particle
      Eigen::Matrix<double, 6, 6> R3;
      for (int al = 0; al < 2; ++al)
        for (int be = 0; be < 2; ++be) R3.block<3, 3>(3 * al, 3 * be) = lub::subBlock3(r, n, al, be);
      Eigen::Matrix<double, 6, 1> x3, f3;
      x3 << Ui.x(), Ui.z(), Wi.y(), Uj.x(), Uj.z(), Wj.y();
      f3 << f(0), f(2), f(4), f(6), f(8), f(10);
      EXPECT_LT((R3 * x3 + f3).norm(), 1e-12 * scale) << "trial " << trial;
    }
  }
}

// The same pressed pair with implicit springs: over each step the spring acts as a dashpot of kn abar dt, so
// an Euler step multiplies the overlap by exactly tau/(tau + dt), stable at any step. Explicit Euler at
// dt = 5 tau multiplies it by 1 - 5 = -4: the pair jumps apart to a gap of 4 delta0.
TEST(Friction, ImplicitSpringsRelaxThePressedPairAtAnyStep) {
  Model m = frictionalModel(2000.0);
  const double tau = m.relaxationTime + 1.0 / (2 * m.kn), delta0 = 0.01;
  for (double dt : {tau / 100, 5 * tau}) {
    Dynamics<3> d(pair2D(Vec3(10, 0, 15), Vec3(12 - delta0, 0, 15)), m, makeCholmodSolver(), 0.0);
    double overlap = delta0;
    for (int k = 0; k < 4; ++k) {
      d.setSpringStep(dt);
      ASSERT_TRUE(d.evaluate(FlowControl{false, 0, 0.0}).ok);
      d.advance(dt, 0.0);
      overlap *= tau / (tau + dt);
      EXPECT_NEAR(-d.pairs().gap[0], overlap, 1e-12) << "dt/tau " << dt / tau << " step " << k;
    }
  }
  Dynamics<3> d(pair2D(Vec3(10, 0, 15), Vec3(12 - delta0, 0, 15)), m, makeCholmodSolver(), 0.0);
  ASSERT_TRUE(d.evaluate(FlowControl{false, 0, 0.0}).ok);
  d.advance(5 * tau, 0.0);
  EXPECT_NEAR(d.pairs().gap[0], 4 * delta0, 1e-12);
}

// The stress of a step with implicit springs is its time average: the spring at mid-step plus the dashpot.
// For the pressed pair along x (unit spheres, abar = 1, volume 30 x 30), with overlaps d0 before and d1 after
// the step: sigma_xx V = r_x F_x, F_x = -kn (d0 + d1)/2 + kn t_r (d0 - d1)/dt (the dashpot of c_n = 4 kn t_r).
TEST(Friction, ImplicitSpringStressIsTheMidStepForce) {
  Model m = frictionalModel(2000.0);
  const double tau = m.relaxationTime + 1.0 / (2 * m.kn), delta0 = 0.01, dt = 5 * tau;
  Dynamics<3> d(pair2D(Vec3(10, 0, 15), Vec3(12 - delta0, 0, 15)), m, makeCholmodSolver(), 0.0);
  d.setSpringStep(dt);
  const Evaluation e = d.evaluate(FlowControl{false, 0, 0.0});
  ASSERT_TRUE(e.ok);
  const double d0 = -d.pairs().gap[0], rx = d.pairs().rij[0].x();
  d.advance(dt, 0.0);
  const double d1 = -d.pairs().gap[0];
  const double fx = -m.kn * 0.5 * (d0 + d1) + m.kn * m.relaxationTime * (d0 - d1) / dt;
  EXPECT_NEAR(e.stress(0, 0) * 900.0, rx * fx, 1e-12 * std::abs(rx * fx));
  EXPECT_NEAR(d1, d0 * tau / (tau + dt), 1e-12);
}

// Pressed and sheared: a 3D pair along the vorticity axis under shear (rate control) relaxes with the same
// tau, since the imposed flow moves both spheres alike; friction is on and its state stays consistent.
TEST(Friction, OverlapRelaxationUnderShear) {
  Model m = frictionalModel(2000.0);
  const double tau = m.relaxationTime + 1.0 / (2 * m.kn), delta0 = 0.01, dt = tau / 100;
  Packing p;
  p.dimension = 3;
  p.box = Box{30.0, 30.0, 30.0, 0.0};
  p.position = {Vec3(10, 10, 12), Vec3(10, 12 - delta0, 12)};
  p.radius = {1.0, 1.0};
  Dynamics<6> d(p, m, makeCholmodSolver(), 0.0);
  double overlap = delta0;
  for (int k = 0; k < 100; ++k) {
    const Evaluation e = d.evaluate(FlowControl{false, 0, 0.5});
    ASSERT_TRUE(e.ok);
    d.advance(dt, 0.5);
    overlap *= 1 - dt / tau;
  }
  EXPECT_NEAR(-d.pairs().gap[0], overlap, 1e-9);
  EXPECT_NEAR(d.pairs().rij[0].x(), 0.0, 1e-12);  // no relative motion along the flow
  EXPECT_GE(d.pairs().state[0], contact::kLocked);  // F_n = 2000 x 0.0037 > F0: frictional
}

// The predictor-corrector on the same relaxation is Heun's method: each step multiplies the overlap by
// 1 - h + h^2/2 with h = dt/tau (docs/physics.md §4.6).
TEST(Friction, PredictorCorrectorIsSecondOrderOnTheRelaxation) {
  Model m = frictionalModel(2000.0);
  const double tau = m.relaxationTime + 1.0 / (2 * m.kn), delta0 = 0.01, h = 0.05;
  Dynamics<3> d(pair2D(Vec3(10, 0, 15), Vec3(12 - delta0, 0, 15)), m, makeCholmodSolver(), 0.0);
  double overlap = delta0;
  for (int k = 0; k < 20; ++k) {
    const Evaluation minus = d.evaluate(FlowControl{false, 0, 0.0});
    d.predict(h * tau, 0.0);
    const Evaluation plus = d.evaluate(FlowControl{false, 0, 0.0});
    ASSERT_TRUE(minus.ok && plus.ok);
    d.correct(h * tau, 0.0, 0.0);
    overlap *= 1 - h + 0.5 * h * h;
  }
  EXPECT_NEAR(-d.pairs().gap[0], overlap, 1e-9);
  // second order: within 1e-3 of exp(-1) at h = 0.05, where Euler is 2.6 % off
  EXPECT_NEAR(-d.pairs().gap[0], delta0 * std::exp(-1.0), 1e-3 * delta0 * std::exp(-1.0));
}

// Stress control with friction on: after a few steps with tangential forces, the solved shear stress is
// still the target.
TEST(Friction, StressControlIdentityWithFriction) {
  PackingRequest q;
  q.dimension = 2;
  q.n = 100;
  q.phi = 0.78;
  Packing p = generatePacking(q);
  for (auto& x : p.position) x *= 0.99;  // squeeze into contact
  p.box.lx *= 0.99;
  p.box.lz *= 0.99;
  Model m = frictionalModel(200.0);
  Dynamics<3> d(p, m, makeCholmodSolver(), 0.3);
  const double target = 5.0 / (6 * M_PI);
  int frictional = 0;
  for (int k = 0; k < 30; ++k) {
    const Evaluation e = d.evaluate(FlowControl{true, target, 0});
    ASSERT_TRUE(e.ok);
    EXPECT_NEAR(e.stress(0, 2), target, 1e-12 * target);
    d.advance(1e-3 / std::max(e.maxSpeed, std::abs(e.shearRate)), e.shearRate);
  }
  for (int k = 0; k < d.pairs().size(); ++k)
    frictional += d.pairs().state[k] >= contact::kLocked && d.pairs().tangential[k].norm() > 0;
  EXPECT_GT(frictional, 5);
}

// A frictional contact across the sheared boundary follows the same relative motion as the same pair in the
// middle of the box: one consistent image convention, and the state and stretch survive the crossing and
// pair-list rebuilds.
TEST(Friction, ContactHistorySurvivesRebuildsAndTheShearedBoundary) {
  const double lz = 30.0, rate = 2.0;
  const Vec3 sep(1.2, 0.0, 1.55);  // |sep| = 1.96: overlapping, F_n = 80 > F0
  auto make = [&](const Vec3& xi) { return pair2D(xi, xi + sep, 30.0, lz, 11.0); };
  Model m = frictionalModel(2000.0);
  Dynamics<3> across(make(Vec3(5.0, 0.0, 0.0005)), m, makeCholmodSolver(), 0.2);  // i is pushed down across z = 0
  Dynamics<3> inside(make(Vec3(5.0, 0.0, 12.0)), m, makeCholmodSolver(), 0.2);
  ASSERT_EQ(across.pairs().size(), 1);
  ASSERT_EQ(inside.pairs().size(), 1);
  ASSERT_EQ(across.pairs().zOffset[0], 0);
  bool crossed = false;
  for (int k = 0; k < 60; ++k) {
    const Evaluation a = across.evaluate(FlowControl{false, 0, rate});
    const Evaluation b = inside.evaluate(FlowControl{false, 0, rate});
    ASSERT_TRUE(a.ok && b.ok);
    across.advance(2e-5, rate);
    inside.advance(2e-5, rate);
    if (k % 20 == 0) across.rebuildPairList();
    crossed = crossed || across.pairs().zOffset[0] != 0;
    ASSERT_EQ(across.pairs().state[0], inside.pairs().state[0]) << "step " << k;
    EXPECT_LT((across.pairs().stretch[0] - inside.pairs().stretch[0]).norm(), 1e-12) << "step " << k;
    EXPECT_LT((across.pairs().rij[0] - inside.pairs().rij[0]).norm(), 1e-9) << "step " << k;
  }
  EXPECT_TRUE(crossed) << "the pair never crossed the boundary: the test lost its point";
  EXPECT_GE(inside.pairs().state[0], contact::kLocked);
  EXPECT_GT(inside.pairs().stretch[0].norm(), 0.0);
}

// The contact evaluator (kernels/contact_force.h): F_n = kn abar delta, the friction law's tangential force,
// and the spring force on i -F_n n + F_t; frictionless laws keep no stretch.
TEST(ContactForce, EvaluatorCombinesTheNormalAndTangentialLaws) {
  const Vec3 n = Vec3(1, 0, 1).normalized();
  const Vec3 stretch(0.001, 0.0, -0.001);  // on the tangent plane of n
  contact::Laws laws{2000.0, true, law(), {}};
  const contact::Force f = contact::evaluateContact(laws, 1.2, -0.01, n, stretch, contact::kLocked);
  EXPECT_DOUBLE_EQ(f.normal, 2000.0 * 1.2 * 1.2 * 0.01);
  EXPECT_EQ(f.state, contact::kLocked);  // |F_t| = 1000 * 1.2 * 0.0014 = 1.7 < mu F_n = 28.8
  EXPECT_LT((f.tangential - 1000.0 * 1.2 * stretch).norm(), 1e-12);
  EXPECT_LT((f.onI(n) - (-f.normal * n + f.tangential)).norm(), 1e-15);
  laws.friction = false;
  const contact::Force g = contact::evaluateContact(laws, 1.2, -0.01, n, stretch, contact::kLocked);
  EXPECT_EQ(g.state, contact::kFrictionless);
  EXPECT_EQ(g.stretch, Vec3::Zero());
  EXPECT_EQ(g.onI(n), -g.normal * n);
}

// Every contact's stored spring force is the evaluator's on its own geometry.
TEST(ContactForce, PairKernelStoresTheEvaluatorsForce) {
  Packing p = pair2D(Vec3(10, 0, 10), Vec3(11.98, 0, 10.1));
  Dynamics<3> d(p, frictionalModel(), makeCholmodSolver(), 0.0);
  ASSERT_TRUE(d.evaluate(FlowControl{false, 0, 1.0}).ok);
  d.advance(1e-4, 1.0);
  const PairSet& s = d.pairs();
  ASSERT_EQ(s.kind[0], PairKind::kContact);
  EXPECT_GE(s.state[0], contact::kLocked);
  EXPECT_DOUBLE_EQ(s.normalForce[0], contact::normalSpringForce(2000.0, 1.0, s.gap[0]));
  EXPECT_LT((s.contactForce[0] - (-s.normalForce[0] * s.normal[0] + s.tangential[0])).norm(), 1e-15);
}

// Static and dynamic friction (contact.mu = mu_s, contact.mu_dynamic = mu_d; LF_DEM's mu_static, mu_dynamic):
// a locked contact slides when |F_t| > mu_s F_n, any other when |F_t| > mu_d F_n; a sliding one is held at
// mu_d F_n. Here F_n = 10 and |F_t| = kt abar |stretch| = 7: between mu_d F_n = 5 and mu_s F_n = 8.
TEST(Friction, StaticAndDynamicCoefficients) {
  friction::Parameters p = law(friction::Cap::kMuFn, 0.8);
  p.muDynamic = 0.5;
  const Vec3 n = Vec3::UnitZ(), stretch(0.007, 0.0, 0.0);  // kt = 1000, abar = 1
  const auto held = friction::frictionLaw(p, stretch, n, 1.0, 10.0, contact::kLocked);
  EXPECT_EQ(held.state, contact::kLocked);
  EXPECT_NEAR(held.force.norm(), 7.0, 1e-12);
  for (int before : {contact::kSliding, contact::kNone}) {
    const auto slid = friction::frictionLaw(p, stretch, n, 1.0, 10.0, before);
    EXPECT_EQ(slid.state, contact::kSliding) << before;
    EXPECT_NEAR(slid.force.norm(), 5.0, 1e-12) << before;
    EXPECT_NEAR(slid.stretch.norm(), 0.005, 1e-15) << before;
  }
  const auto broke = friction::frictionLaw(p, 2.0 * stretch, n, 1.0, 10.0, contact::kLocked);  // 14 > 8
  EXPECT_EQ(broke.state, contact::kSliding);
  EXPECT_NEAR(broke.force.norm(), 5.0, 1e-12);
  // LF_DEM's output step applies the law once more to the held force, against mu_d F_n: a force just under
  // it is locked, one just over it sliding
  EXPECT_EQ(friction::reappliedState(p, Vec3(5.0 * (1 - 1e-12), 0, 0), 10.0), contact::kLocked);
  EXPECT_EQ(friction::reappliedState(p, Vec3(5.0 * (1 + 1e-12), 0, 0), 10.0), contact::kSliding);
}

// contact.mu_dynamic follows contact.mu unless given.
TEST(Friction, DynamicCoefficientDefaultsToTheStaticOne) {
  EXPECT_EQ(sceneFromOverrides({"contact.mu=0.3"}).friction.muDynamic, 0.3);
  const Scene s = sceneFromOverrides({"contact.mu=0.3", "contact.mu_dynamic=0.2"});
  EXPECT_EQ(s.friction.mu, 0.3);
  EXPECT_EQ(s.friction.muDynamic, 0.2);
  EXPECT_NE(resolvedToml(s).find("mu_dynamic = 0.2"), std::string::npos);
}
