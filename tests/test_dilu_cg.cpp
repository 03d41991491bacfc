// Block DILU conjugate gradients by Eisenstat's trick (engine/linalg/dilu_cg.h): exact in one iteration where
// DILU is the matrix itself (a block-tridiagonal chain), the direct solution on a 3D resistance matrix in
// far fewer iterations than block Jacobi, a warm start, zero right-hand sides, a pivot that is not positive
// definite, and the same bits at one and two threads (a run's velocities against Cholesky: test_solver.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/core/parallel.h"
#include "engine/linalg/block_jacobi.h"
#include "engine/linalg/dilu_cg.h"
#include "engine/linalg/pcg.h"
#include "engine/physics/dynamics.h"
#include "fixtures.h"

using namespace thicket;

namespace {

// A symmetric positive definite matrix of n x n blocks of size 3 on a chain (block i coupled to i + 1), upper
// triangle in compressed columns: a tree of blocks, on which DILU has no fill to drop.
struct Chain {
  SparsePattern pattern;
  std::vector<double> values;
};

Chain chain(int blocks) {
  constexpr int B = 3;
  Chain c;
  c.pattern.n = B * blocks;
  c.pattern.colptr.push_back(0);
  for (int j = 0; j < blocks; ++j)
    for (int k = 0; k < B; ++k) {
      if (j > 0)
        for (int r = 0; r < B; ++r) {  // the coupling to the previous block: rows of block j - 1
          c.pattern.rowidx.push_back(B * (j - 1) + r);
          c.values.push_back(-0.4 - 0.05 * r + 0.03 * k + 0.01 * std::sin(j));
        }
      for (int r = 0; r <= k; ++r) {  // the diagonal block's upper triangle
        c.pattern.rowidx.push_back(B * j + r);
        c.values.push_back(r == k ? 4.0 + 0.5 * std::cos(0.3 * j) : 0.2 + 0.1 * r);
      }
      c.pattern.colptr.push_back(static_cast<int>(c.pattern.rowidx.size()));
    }
  return c;
}

std::vector<double> directSolve(const SparsePattern& p, const std::vector<double>& values, const std::vector<double>& b,
                                int ncols) {
  auto exact = makeCholmodSolver();
  exact->analyze(p);
  EXPECT_TRUE(exact->factorize(values));
  std::vector<double> x(b.size());
  exact->solve(b.data(), x.data(), ncols);
  return x;
}

}  // namespace

TEST(DiluCg, ChainIsSolvedInOneIteration) {
  const Chain m = chain(40);
  const SymmetricCsr csr = SymmetricCsr::fromUpper(m.pattern, 3);
  const int n = m.pattern.n;
  std::vector<double> b(2 * n), x(2 * n);
  for (int i = 0; i < 2 * n; ++i) b[i] = std::sin(0.7 * i) + (i < n ? 0.2 : -0.1);
  auto dilu = makeDiluConjugateGradients(3);
  dilu->analyze(csr);
  ASSERT_TRUE(dilu->factorize(m.values));
  const PcgResult r = dilu->solve(b.data(), x.data(), 2, 1e-12, 50, false);
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 2);  // M = A on a tree: the preconditioned transformed matrix is the identity
  EXPECT_LE(r.worstResidual, 1e-12);
  const std::vector<double> direct = directSolve(m.pattern, m.values, b, 2);
  for (int i = 0; i < 2 * n; ++i) EXPECT_NEAR(x[i], direct[i], 1e-11 * (1 + std::abs(direct[i]))) << i;
}

// A 3D resistance matrix (6 x 6 blocks, pairs near contact): the direct solution to the tolerance, in at most
// half block Jacobi's iterations; from that solution no iteration; from a guess near it fewer than cold.
TEST(DiluCg, ResistanceMatrixSolvedInFewerIterationsThanBlockJacobi) {
  const fixture::Resistance m = fixture::squeezedResistance3D(150);
  const SparsePattern& pattern = m.pattern;
  const SymmetricCsr csr = SymmetricCsr::fromUpper(pattern, 6);
  const int n = pattern.n;
  std::vector<double> b(2 * n);
  for (int i = 0; i < 2 * n; ++i) b[i] = std::cos(0.21 * i) + (i < n ? 0.3 : -0.1);
  const std::vector<double> direct = directSolve(pattern, m.values, b, 2);
  auto dilu = makeDiluConjugateGradients(6);
  dilu->analyze(csr);
  ASSERT_TRUE(dilu->factorize(m.values));
  std::vector<double> x(2 * n);
  const PcgResult r = dilu->solve(b.data(), x.data(), 2, 1e-10, 2000, false);
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.worstResidual, 1e-10);
  for (int i = 0; i < 2 * n; ++i) EXPECT_NEAR(x[i], direct[i], 1e-7 * (1 + std::abs(direct[i]))) << i;
  auto jacobi = makeBlockJacobi(6);
  jacobi->analyze(pattern);
  ASSERT_TRUE(jacobi->factorize(m.values));
  std::vector<double> xj(2 * n);
  PcgScratch scratch;
  const PcgResult rj = preconditionedCg(csr, m.values, *jacobi, b.data(), xj.data(), 2, 1e-10, 2000, scratch);
  ASSERT_TRUE(rj.converged);
  EXPECT_GT(rj.iterations, 10);
  EXPECT_LE(2 * r.iterations, rj.iterations) << "DILU " << r.iterations << ", block Jacobi " << rj.iterations;
  std::vector<double> atSolution = direct;
  const PcgResult none = dilu->solve(b.data(), atSolution.data(), 2, 1e-10, 2000, true);
  EXPECT_TRUE(none.converged);
  EXPECT_EQ(none.iterations, 0);
  std::vector<double> near = direct;
  for (int i = 0; i < 2 * n; ++i) near[i] *= 1 + 1e-5 * std::sin(1.3 * i);
  const PcgResult warm = dilu->solve(b.data(), near.data(), 2, 1e-10, 2000, true);
  ASSERT_TRUE(warm.converged);
  EXPECT_LT(warm.iterations, r.iterations);
  // too few iterations: reported, not hidden
  std::vector<double> capped(2 * n);
  const PcgResult c = dilu->solve(b.data(), capped.data(), 2, 1e-14, 1, false);
  EXPECT_FALSE(c.converged);
  EXPECT_GT(c.worstResidual, 1e-14);
}

TEST(DiluCg, ZeroRightHandSideGivesZero) {
  const Chain m = chain(10);
  const SymmetricCsr csr = SymmetricCsr::fromUpper(m.pattern, 3);
  auto dilu = makeDiluConjugateGradients(3);
  dilu->analyze(csr);
  ASSERT_TRUE(dilu->factorize(m.values));
  std::vector<double> zero(m.pattern.n, 0.0), x(m.pattern.n, 1.0);
  const PcgResult r = dilu->solve(zero.data(), x.data(), 1, 1e-10, 5, true);
  EXPECT_TRUE(r.converged);
  for (double v : x) EXPECT_EQ(v, 0.0);
}

TEST(DiluCg, PivotNotPositiveDefiniteIsRefused) {
  Chain m = chain(4);
  for (int c = 0; c < m.pattern.n; ++c)  // the last diagonal block negative
    if (c >= 9)
      for (int p = m.pattern.colptr[c]; p < m.pattern.colptr[c + 1]; ++p)
        if (m.pattern.rowidx[p] == c) m.values[p] = -1.0;
  const SymmetricCsr csr = SymmetricCsr::fromUpper(m.pattern, 3);
  auto dilu = makeDiluConjugateGradients(3);
  dilu->analyze(csr);
  EXPECT_FALSE(dilu->factorize(m.values));
  EXPECT_THROW(makeDiluConjugateGradients(4), std::logic_error);
  auto six = makeDiluConjugateGradients(6);
  EXPECT_THROW(six->analyze(csr), std::logic_error);  // blocks of 3 handed to a solver of 6
}

TEST(DiluCg, SameBitsAtOneAndTwoThreads) {
  const fixture::Resistance m = fixture::squeezedResistance3D(400);
  const SparsePattern& pattern = m.pattern;
  const SymmetricCsr csr = SymmetricCsr::fromUpper(pattern, 6);
  const int n = pattern.n;
  std::vector<double> b(2 * n), x[2];
  for (int i = 0; i < 2 * n; ++i) b[i] = std::sin(0.37 * i) + (i < n ? 0.5 : -0.2);
  for (int threads : {1, 2}) {
    const ThreadLimit limit(threads);
    auto dilu = makeDiluConjugateGradients(6);
    dilu->analyze(csr);
    ASSERT_TRUE(dilu->factorize(m.values));
    x[threads - 1].assign(2 * n, 0.0);
    const PcgResult r = dilu->solve(b.data(), x[threads - 1].data(), 2, 1e-10, 2000, false);
    ASSERT_TRUE(r.converged);
  }
  for (int i = 0; i < 2 * n; ++i) ASSERT_EQ(x[0][i], x[1][i]) << "entry " << i;
}
