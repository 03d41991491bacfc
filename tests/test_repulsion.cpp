// The repulsive-force model's repulsion (kernels/repulsion.h, docs/physics.md §3.7): the force law against
// values by hand, its place in the pair kernel, the motion and the stress it causes, and its keys.
#include <cmath>
#include <gtest/gtest.h>

#include "engine/config/config.h"
#include "engine/core/errors.h"
#include "engine/physics/dynamics.h"
#include "fixtures.h"
#include "kernels/stresslet.h"

using namespace thicket;

namespace {

repulsion::Parameters repel(double force, double length = 0.05) { return {force, length}; }

Packing twoSpheres(double xi, double a1, double angle) {
  Packing p;
  p.dimension = 2;
  p.box = Box{30.0, 0.0, 30.0, 0.0};
  const double d = (2.0 + xi) * 0.5 * (1.0 + a1);
  p.position = {Vec3(14.0, 0.0, 14.0), Vec3(14.0 + d * std::cos(angle), 0.0, 14.0 + d * std::sin(angle))};
  p.radius = {1.0, a1};
  return p;
}

Model repulsive(double force) {
  Model m;
  m.repulsion = repel(force);
  return m;
}

}  // namespace

// F_R = F_R0 a_i a_j/(a_i + a_j) exp(-h/lambda), h = xi abar; F_R0 a_i a_j/(a_i + a_j) in contact.
TEST(Repulsion, ForceLawByHand) {
  EXPECT_DOUBLE_EQ(repulsion::repulsiveForce(repel(1.0), 1.0, 1.0, 0.1), 0.5 * std::exp(-2.0));
  EXPECT_DOUBLE_EQ(repulsion::repulsiveForce(repel(2.0, 0.1), 1.0, 1.4, 0.05), 2.0 * 1.4 / 2.4 * std::exp(-0.6));
  EXPECT_DOUBLE_EQ(repulsion::repulsiveForce(repel(3.0), 1.0, 1.4, -0.01), 3.0 * 1.4 / 2.4);
  EXPECT_DOUBLE_EQ(repulsion::repulsiveForce(repel(3.0), 1.0, 1.0, 0.0), 1.5);
  EXPECT_FALSE(repel(0.0).on());
  EXPECT_TRUE(repel(1e-9).on());
}

// The pair kernel stores F_R for every pair inside the lubrication cutoff (LF_DEM's interaction range) and
// nothing beyond it; with the repulsion off it keeps no array at all.
TEST(Repulsion, PairKernelStoresItInRange) {
  for (double xi : {-0.01, 0.02, 0.3, 0.6}) {
    const Packing p = twoSpheres(xi, 1.4, 0.3);
    const PairSet s = fixture::pairSetFor(p, repulsive(1.0));
    ASSERT_EQ(s.size(), 1);
    ASSERT_EQ(s.repulsion.size(), 1u);
    const double expected = xi < 0.5 ? repulsion::repulsiveForce(repel(1.0), 1.0, 1.4, s.gap[0]) : 0.0;
    EXPECT_NEAR(s.gap[0], xi, 1e-12);
    EXPECT_DOUBLE_EQ(s.repulsion[0], expected) << "xi " << xi;
    EXPECT_TRUE(fixture::pairSetFor(p, Model{}).repulsion.empty());
  }
}

// Two unit disks at reduced gap h, no flow: the repulsion parts them at 2 F_R/(1 + (1/2)/(h + delta)), the
// squeeze mobility of the lubrication test (tests/test_dynamics.cpp) run backwards.
TEST(Repulsion, PartsTwoDisksAtTheLubricationRate) {
  for (double h : {0.01, 0.05, 0.2}) {
    Dynamics<3> d(twoSpheres(h, 1.0, 0.0), repulsive(1.0), makeCholmodSolver(), 0.0);
    const Evaluation e = d.evaluate(FlowControl{false, 0, 0.0});
    ASSERT_TRUE(e.ok) << e.failure;
    const double fr = 0.5 * std::exp(-h / 0.05);
    const double expected = 2 * fr / (1.0 + 0.5 / (h + 1e-3));
    const auto& u = d.nonAffineVelocity();
    EXPECT_NEAR(u[1].x() - u[0].x(), expected, 1e-10 * expected) << "gap " << h;
  }
}

// Its stress is r_ij (x) F_i per unit area (LF_DEM's XF term), rate independent: all in S0, and the shear
// functional (between records) gives the same x z entry as the whole tensor.
TEST(Repulsion, StressIsTheXFTermOfThePair) {
  const Packing p = twoSpheres(0.04, 1.4, M_PI / 4);
  Dynamics<3> d(p, repulsive(2.0), makeCholmodSolver(), 0.0);
  const Evaluation e = d.evaluate(FlowControl{false, 0, 1.0});
  ASSERT_TRUE(e.ok);
  const PairSet& s = d.pairs();
  const Vec3 fi = -s.repulsion[0] * s.normal[0];
  const Mat3 expected = stresslet::contactStress(s.rij[0], fi) / p.box.volume();
  EXPECT_LT((e.parts.repulsion.S0 - expected).norm(), 1e-14);
  EXPECT_EQ(e.parts.repulsion.S1.norm(), 0.0);
  EXPECT_LT(expected(0, 2), 0.0);  // a pair along the extensional axis pushed apart thins the flow
  Dynamics<3> shear(p, repulsive(2.0), makeCholmodSolver(), 0.0);
  const Evaluation b = shear.evaluate(FlowControl{false, 0, 1.0}, false);
  EXPECT_NEAR(b.parts.repulsion.S0(0, 2), expected(0, 2), 1e-15);
  Dynamics<3> off(p, Model{}, makeCholmodSolver(), 0.0);
  EXPECT_EQ(off.evaluate(FlowControl{false, 0, 1.0}).parts.repulsion.S0.norm(), 0.0);
}

// repulsion.force (F_R0/F0, default 0: off) and repulsion.length (lambda/a, default 0.05, LF_DEM's).
TEST(Repulsion, Keys) {
  const Scene plain = sceneFromOverrides({});
  EXPECT_EQ(plain.repulsion.force, 0.0);
  EXPECT_EQ(plain.repulsion.length, 0.05);
  const Scene s = sceneFromOverrides({"repulsion.force=1", "repulsion.length=0.02", "contact.friction_law=\"coulomb\""});
  EXPECT_EQ(s.repulsion.force, 1.0);
  EXPECT_EQ(s.repulsion.length, 0.02);
  EXPECT_THROW(sceneFromOverrides({"repulsion.length=0"}), InputError);
  EXPECT_THROW(sceneFromOverrides({"repulsion.force=-1"}), InputError);
}
