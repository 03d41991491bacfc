// The parallel path against simple serial references (OpenMM's habit): cell list vs all pairs, sparse
// assembly vs a dense serial build, CHOLMOD vs Eigen's dense Cholesky; N <= 100, 2D and 3D, 1e-10 relative.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "engine/physics/dynamics.h"
#include "engine/physics/hydro.h"
#include "engine/linalg/solver.h"
#include "fixtures.h"

using namespace thicket;
using thicket::fixture::countKind;
using thicket::fixture::pairSetFor;
using thicket::fixture::squeezedPacking;

namespace {

struct Case {
  int dimension, n;
  double phi;
};
const Case kCases[] = {{2, 100, 0.75}, {2, 60, 0.5}, {3, 100, 0.5}, {3, 80, 0.55}};

template <int D>
Eigen::MatrixXd denseFromSparse(const BlockLayout<D>& L, const std::vector<double>& v) {
  const int n = L.pattern.n;
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c < n; ++c)
    for (int e = L.pattern.colptr[c]; e < L.pattern.colptr[c + 1]; ++e) {
      EXPECT_LE(L.pattern.rowidx[e], c) << "entry below the diagonal";
      m(L.pattern.rowidx[e], c) = v[e];
      m(c, L.pattern.rowidx[e]) = v[e];
    }
  return m;
}

template <int D>
void checkAssemblyAndSolve(const Packing& p, const Model& m = Model{}) {
  const PairSet pairs = pairSetFor(p, m);
  ASSERT_GT(countKind(pairs, PairKind::kContact), 0);
  ASSERT_GT(countKind(pairs, PairKind::kLubrication), 0);
  ASSERT_GT(countKind(pairs, PairKind::kIdle), 0);
  const auto L = BlockLayout<D>::build(pairs.list, p.size());
  std::vector<double> values;
  AssemblyScratch<D> scratch;
  assembleResistance<D>(L, pairs, p.radius, m, values, scratch);
  const Eigen::MatrixXd sparse = denseFromSparse(L, values);
  const Eigen::MatrixXd dense = denseResistance<D>(pairs, p.radius, m);
  EXPECT_LT((sparse - dense).cwiseAbs().maxCoeff(), 1e-10 * dense.cwiseAbs().maxCoeff());
  EXPECT_LT((dense - dense.transpose()).cwiseAbs().maxCoeff(), 1e-12 * dense.cwiseAbs().maxCoeff());
  Eigen::LLT<Eigen::MatrixXd> llt(dense);
  ASSERT_EQ(llt.info(), Eigen::Success) << "R_FU is not positive definite";

  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  const int rows = D * p.size();
  std::vector<double> rhs(2 * rows), x(2 * rows), y(2 * rows);
  for (double& r : rhs) r = g(rng);
  auto chol = makeCholmodSolver();
  auto ref = makeDenseSolver();
  for (auto* s : {chol.get(), ref.get()}) {
    s->analyze(L.pattern);
    ASSERT_TRUE(s->factorize(values)) << s->name();
  }
  chol->solve(rhs.data(), x.data(), 2);
  ref->solve(rhs.data(), y.data(), 2);
  Eigen::Map<Eigen::VectorXd> X(x.data(), 2 * rows), Y(y.data(), 2 * rows);
  EXPECT_LT((X - Y).norm(), 1e-10 * Y.norm());
}

// Friction with locked contacts and implicit springs over a step of 2e-3.
Model frictionalImplicitSprings() {
  Model m;
  m.friction = true;
  m.frictionLaw.kt = 0.5 * m.kn;
  m.springStep = 2e-3;
  return m;
}

}  // namespace

TEST(Oracle, PairListMatchesAllPairs) {
  for (const auto& c : kCases) {
    const Packing p = squeezedPacking(c.dimension, c.n, c.phi, 0.985);
    for (double skin : {0.0, 0.4}) {
      PairCriterion crit;
      crit.skin = skin;
      const PairList fast = buildPairList(p.box, p.position, p.radius, crit);
      const PairList ref = buildPairListAllPairs(p.box, p.position, p.radius, crit);
      EXPECT_GT(ref.size(), 0);
      EXPECT_EQ(fast.first, ref.first) << c.dimension << "D n=" << c.n;
      EXPECT_EQ(fast.second, ref.second);
      EXPECT_EQ(fast.touch, ref.touch);
    }
  }
}

TEST(Oracle, PairListAcrossTheShearedBoundaryAtEveryOffset) {
  Packing p = squeezedPacking(2, 100, 0.75, 0.99);
  PairCriterion crit;
  for (int k = 0; k < 16; ++k) {
    p.box.offset = p.box.lx * k / 16.0;
    EXPECT_EQ(buildPairList(p.box, p.position, p.radius, crit).first,
              buildPairListAllPairs(p.box, p.position, p.radius, crit).first);
    EXPECT_EQ(buildPairList(p.box, p.position, p.radius, crit).second,
              buildPairListAllPairs(p.box, p.position, p.radius, crit).second);
  }
}

TEST(Oracle, AssemblyAndCholmodSolve2D) {
  for (const auto& c : kCases)
    if (c.dimension == 2) checkAssemblyAndSolve<3>(squeezedPacking(2, c.n, c.phi, 0.985));
}

TEST(Oracle, AssemblyAndCholmodSolve3D) {
  for (const auto& c : kCases)
    if (c.dimension == 3) checkAssemblyAndSolve<6>(squeezedPacking(3, c.n, c.phi, 0.985));
}

// The same with friction and implicit springs (contact.springs = "implicit"): their blocks are assembled in
// parallel as in the dense build, and the matrix stays positive definite.
TEST(Oracle, AssemblyAndCholmodSolveWithImplicitSprings) {
  const Model m = frictionalImplicitSprings();
  const Packing p2 = squeezedPacking(2, 100, 0.75, 0.985), p3 = squeezedPacking(3, 100, 0.5, 0.985);
  const PairSet s2 = pairSetFor(p2, m);
  ASSERT_GT(std::count(s2.state.begin(), s2.state.end(), contact::kLocked), 0);  // tangential springs too
  checkAssemblyAndSolve<3>(p2, m);
  checkAssemblyAndSolve<6>(p3, m);
}

// The 3-unknown monolayer solve equals the 6-unknown solve of the same packing (docs/physics.md §2.8), also with
// friction and implicit springs.
TEST(Oracle, MonolayerThreeUnknownsEqualSix) {
  const Packing p = squeezedPacking(2, 100, 0.75, 0.985);
  for (const Model& m : {Model{}, frictionalImplicitSprings()}) {
    Dynamics<3> d3(p, m, makeCholmodSolver(), 0.3);
    Dynamics<6> d6(p, m, makeCholmodSolver(), 0.3);
    FlowControl flow{true, 1.0 / (6 * M_PI), 0};
    const Evaluation e3 = d3.evaluate(flow), e6 = d6.evaluate(flow);
    ASSERT_TRUE(e3.ok && e6.ok);
    EXPECT_NEAR(e3.shearRate, e6.shearRate, 1e-10 * std::abs(e6.shearRate));
    EXPECT_LT((e3.stress - e6.stress).norm(), 1e-10 * e6.stress.norm());
    double scale = 0, diff = 0, outOfPlane = 0;
    for (int i = 0; i < p.size(); ++i) {
      scale = std::max(scale, d6.velocity()[i].norm() + d6.angularVelocity()[i].norm());
      diff = std::max(diff, (d3.velocity()[i] - d6.velocity()[i]).norm() +
                                (d3.angularVelocity()[i] - d6.angularVelocity()[i]).norm());
      outOfPlane = std::max({outOfPlane, std::abs(d6.velocity()[i].y()), std::abs(d6.angularVelocity()[i].x()),
                             std::abs(d6.angularVelocity()[i].z())});
    }
    EXPECT_LT(diff, 1e-10 * scale);
    EXPECT_LT(outOfPlane, 1e-12 * scale);
  }
}
