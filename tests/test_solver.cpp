// The CHOLMOD doorway: OpenMP regions run inline (engine/linalg/openmp_inline.h) give the same factor, bit for
// bit, as libgomp's; the matrix permuted once per pattern solves as a dense reference; conjugate gradients
// (engine/linalg/pcg.h, engine/linalg/block_jacobi.h) against direct solves, and the same bits at one and two
// threads; serialBeside (engine/core/parallel.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "engine/linalg/block_jacobi.h"
#include "engine/physics/dynamics.h"
#include "engine/linalg/openmp_inline.h"
#include "engine/core/parallel.h"
#include "engine/linalg/pcg.h"
#include "fixtures.h"

extern "C" void GOMP_parallel(void (*body)(void*), void* data, unsigned threads, unsigned flags);

using namespace thicket;

namespace {

struct RegionLog {
  int calls = 0;
  std::thread::id thread;
};

void recordRegion(void* data) {
  auto* log = static_cast<RegionLog*>(data);
  ++log->calls;
  log->thread = std::this_thread::get_id();
}

// Solution of R x = b for a squeezed 2D packing, with the regions inline or not.
std::vector<double> solveSqueezed(bool inlineRegions) {
  setOpenmpInline(inlineRegions);
  Dynamics<3> dyn(fixture::squeezedPacking(2, 400, 0.78, 0.985), Model{}, makeCholmodSolver(), 0.3);
  dyn.assemble();
  EXPECT_TRUE(dyn.factorize());
  std::vector<double> rhs(dyn.layout().pattern.n * 2), x;
  for (std::size_t k = 0; k < rhs.size(); ++k) rhs[k] = std::sin(0.37 * static_cast<double>(k));
  dyn.solve(rhs, x, 2);
  setOpenmpInline(false);
  return x;
}

}  // namespace

TEST(OpenmpInline, RegionRunsOnceOnTheCallingThread) {
  setOpenmpInline(true);
  RegionLog log;
  GOMP_parallel(recordRegion, &log, 4, 0);
  setOpenmpInline(false);
  EXPECT_EQ(log.calls, 1);
  EXPECT_EQ(log.thread, std::this_thread::get_id());
}

TEST(OpenmpInline, FactorIsBitIdenticalToLibgomps) {
  const std::vector<double> viaLibgomp = solveSqueezed(false);
  const std::vector<double> inlined = solveSqueezed(true);
  ASSERT_EQ(viaLibgomp.size(), inlined.size());
  ASSERT_GT(inlined.size(), 1000u);
  for (std::size_t k = 0; k < inlined.size(); ++k) ASSERT_EQ(inlined[k], viaLibgomp[k]) << "entry " << k;
}

// CHOLMOD's clock, read only for its statistics, is the program's own constant one (solver_cholmod.cpp): this
// fails if a change in the link lets libsuitesparseconfig's clock back in.
extern "C" double SuiteSparse_time(void);
TEST(CholmodDoorway, StatisticsClockIsSkipped) { EXPECT_EQ(SuiteSparse_time(), 0.0); }

// The supernodal matrix handed to CHOLMOD already permuted, as the lower triangle, solves R x = b (with the
// doorway's own supernodal solve for one or two columns) as Eigen's dense Cholesky does, in 2D and 3D, with CHOLMOD's default ordering and with nested dissection (the 2D run
// default), over a few steps with pattern changes. (Bit for bit against CHOLMOD's own path: the regression
// scene, tests/test_regression_s2.py, runs the supernodal and the simplicial method to 1e-12.)
TEST(CholmodDoorway, PermutedLowerTriangleSolvesAsTheDenseReference) {
  for (int dim : {2, 3}) for (const char* ordering : {"default", "nesdis"}) {
    CholmodOptions o;
    o.ordering = ordering;
    auto go = [&](auto dyn) {
      for (int step = 0; step < 3; ++step) {
        const Evaluation e = dyn.evaluate(FlowControl{true, 1.0 / (6 * M_PI), 0});
        ASSERT_TRUE(e.ok);
        const SparsePattern& p = dyn.layout().pattern;
        std::unique_ptr<LinearSolver> dense = makeDenseSolver();
        dense->analyze(p);
        ASSERT_TRUE(dense->factorize(dyn.matrixValues()));
        for (int ncols : {1, 2, 3}) {  // 1 and 2: the doorway's own supernodal solve; 3: CHOLMOD's
          std::vector<double> rhs(ncols * p.n), viaCholmod, viaDense(ncols * p.n);
          for (int k = 0; k < ncols * p.n; ++k) rhs[k] = std::sin(0.37 * k + step);
          dyn.solve(rhs, viaCholmod, ncols);
          dense->solve(rhs.data(), viaDense.data(), ncols);
          double worst = 0, scale = 0;
          for (int k = 0; k < ncols * p.n; ++k) {
            worst = std::max(worst, std::abs(viaCholmod[k] - viaDense[k]));
            scale = std::max(scale, std::abs(viaDense[k]));
          }
          EXPECT_LT(worst, 1e-10 * scale) << dim << "D, " << ordering << ", step " << step << ", " << ncols << " columns";
        }
        dyn.advance(2e-2, e.shearRate);
      }
      EXPECT_GT(dyn.analyses(), 1) << "the pattern changed";
    };
    const Packing p = fixture::squeezedPacking(dim, 150, dim == 2 ? 0.78 : 0.55, 0.985);
    if (dim == 2) {
      go(Dynamics<3>(p, Model{}, makeCholmodSolver(o), 0.0));
    } else {
      go(Dynamics<6>(p, Model{}, makeCholmodSolver(o), 0.0));
    }
  }
}

// Conjugate gradients (engine/linalg/pcg.h).
namespace {

// A symmetric positive definite matrix on a banded pattern (upper triangle), scaled entries.
struct Banded {
  SparsePattern pattern;
  std::vector<double> values;
};

Banded banded(int n, double shift) {
  Banded m;
  m.pattern.n = n;
  m.pattern.colptr.push_back(0);
  for (int j = 0; j < n; ++j) {
    for (int i = std::max(0, j - 3); i <= j; ++i) {
      m.pattern.rowidx.push_back(i);
      m.values.push_back(i == j ? 8.0 + shift * std::cos(j) : -1.0 + 0.1 * std::sin(i + j));
    }
    m.pattern.colptr.push_back(static_cast<int>(m.pattern.rowidx.size()));
  }
  return m;
}

std::vector<double> dense(const Banded& m) {
  const int n = m.pattern.n;
  std::vector<double> a(n * n, 0.0);
  for (int j = 0; j < n; ++j)
    for (int p = m.pattern.colptr[j]; p < m.pattern.colptr[j + 1]; ++p) {
      const int i = m.pattern.rowidx[p];
      a[i * n + j] = a[j * n + i] = m.values[p];
    }
  return a;
}

}  // namespace

TEST(Pcg, SymmetricMultiplyMatchesTheDenseProduct) {
  const Banded m = banded(40, 0.5);
  const std::vector<double> a = dense(m);
  const SymmetricCsr csr = SymmetricCsr::fromUpper(m.pattern);
  EXPECT_EQ(csr.nnz(), 2 * m.pattern.nnz() - 40);
  std::vector<double> full(csr.nnz());
  for (int e = 0; e < csr.nnz(); ++e) full[e] = m.values[csr.source[e]];
  std::vector<double> x(80), y(80);
  for (int i = 0; i < 80; ++i) x[i] = 1.0 + 0.3 * i - 0.01 * i * i;
  symmetricMultiply(csr, full, x.data(), y.data(), 2);
  for (int c = 0; c < 2; ++c)
    for (int i = 0; i < 40; ++i) {
      double expect = 0;
      for (int j = 0; j < 40; ++j) expect += a[i * 40 + j] * x[40 * c + j];
      EXPECT_NEAR(y[40 * c + i], expect, 1e-12 * (1 + std::abs(expect))) << c << " " << i;
    }
}

// The block-row product on a real resistance pattern (D x D blocks per particle): against the dense
// product, and the same bits as a plain serial loop over scalar rows (the same order of sums; the product
// takes AVX2 where the processor has it, without fused multiply-adds).
template <int D>
void blockProductMatchesScalarAndDense(const Packing& p) {
  Dynamics<D> dyn(p, Model{}, makeCholmodSolver(), 0.3);
  dyn.assemble();
  const SparsePattern& pattern = dyn.layout().pattern;
  const std::vector<double>& values = dyn.matrixValues();
  const int n = pattern.n;
  const SymmetricCsr blocks = SymmetricCsr::fromUpper(pattern, D), scalars = SymmetricCsr::fromUpper(pattern);
  EXPECT_EQ(blocks.block, D);
  EXPECT_EQ(blocks.nnz(), scalars.nnz());
  EXPECT_EQ(static_cast<int>(blocks.rowptr.size()), n / D + 1);
  std::vector<double> fullBlocks(blocks.nnz()), fullScalars(scalars.nnz());
  for (int e = 0; e < blocks.nnz(); ++e) fullBlocks[e] = values[blocks.source[e]];
  for (int e = 0; e < scalars.nnz(); ++e) fullScalars[e] = values[scalars.source[e]];
  for (int ncols : {1, 2, 3}) {
    std::vector<double> x(n * ncols), yb(n * ncols), ys(n * ncols);
    for (int k = 0; k < n * ncols; ++k) x[k] = std::sin(0.37 * k) + 0.1 * (k % 7);
    symmetricMultiply(blocks, fullBlocks, x.data(), yb.data(), ncols);
    for (int c = 0; c < ncols; ++c)  // the serial reference: scalar rows, ascending columns
      for (int i = 0; i < n; ++i) {
        double sum = 0;
        for (int e = scalars.rowptr[i]; e < scalars.rowptr[i + 1]; ++e) sum += fullScalars[e] * x[c * n + scalars.col[e]];
        ys[c * n + i] = sum;
      }
    std::vector<double> y1(n * ncols);
    symmetricMultiply(scalars, fullScalars, x.data(), y1.data(), ncols);
    for (int k = 0; k < n * ncols; ++k) {
      ASSERT_EQ(yb[k], ys[k]) << ncols << " columns, entry " << k;
      ASSERT_EQ(y1[k], ys[k]) << ncols << " columns, entry " << k;
    }
  }
  std::vector<double> dense(static_cast<std::size_t>(n) * n, 0.0), x(n), y(n);
  for (int j = 0; j < n; ++j)
    for (int q = pattern.colptr[j]; q < pattern.colptr[j + 1]; ++q)
      dense[pattern.rowidx[q] * n + j] = dense[j * n + pattern.rowidx[q]] = values[q];
  for (int k = 0; k < n; ++k) x[k] = std::cos(0.11 * k);
  symmetricMultiply(blocks, fullBlocks, x.data(), y.data(), 1);
  for (int i = 0; i < n; ++i) {
    double expect = 0, scale = 0;
    for (int j = 0; j < n; ++j) {
      expect += dense[i * n + j] * x[j];
      scale += std::abs(dense[i * n + j] * x[j]);
    }
    EXPECT_NEAR(y[i], expect, 1e-13 * (1 + scale)) << "row " << i;
  }
}

TEST(Pcg, BlockRowProductMatchesTheScalarOneAndTheDenseProduct) {
  blockProductMatchesScalarAndDense<3>(fixture::squeezedPacking(2, 120, 0.78, 0.985));
  blockProductMatchesScalarAndDense<6>(fixture::squeezedPacking(3, 80, 0.55, 0.985));
}

TEST(Pcg, BlockRowsNeedWholeBlocks) {
  const Banded m = banded(12, 0.5);  // bandwidth 3: its rows do not share blocks of 3 columns
  EXPECT_THROW(SymmetricCsr::fromUpper(m.pattern, 3), std::logic_error);
  EXPECT_THROW(SymmetricCsr::fromUpper(m.pattern, 5), std::logic_error);  // 12 is not a multiple of 5
  EXPECT_THROW(SymmetricCsr::fromUpper(m.pattern, 0), std::logic_error);
  EXPECT_EQ(SymmetricCsr::fromUpper(m.pattern, 1).nnz(), 2 * m.pattern.nnz() - 12);
}

TEST(Pcg, ExactFactorNeedsNoIteration) {
  const Banded m = banded(60, 0.5);
  auto solver = makeCholmodSolver();
  solver->analyze(m.pattern);
  ASSERT_TRUE(solver->factorize(m.values));
  std::vector<double> b(120), x(120);
  for (int i = 0; i < 120; ++i) b[i] = std::sin(0.7 * i);
  PcgScratch scratch;
  const PcgResult r = preconditionedCg(SymmetricCsr::fromUpper(m.pattern), m.values, *solver, b.data(), x.data(), 2, 1e-10, 5, scratch);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LT(r.worstResidual, 1e-12);
}

TEST(Pcg, EarlierFactorConvergesToTheNewMatrixsSolution) {
  const Banded old = banded(80, 0.5), now = banded(80, 2.0);  // diagonal changed by up to 1.5 of 8
  auto solver = makeCholmodSolver();
  solver->analyze(old.pattern);
  ASSERT_TRUE(solver->factorize(old.values));
  std::vector<double> b(160), x(160), direct(160);
  for (int i = 0; i < 160; ++i) b[i] = (i < 80) ? 1.0 + 0.01 * i : std::cos(0.2 * i);
  b[10] = 0;  // a zero entry, and a zero column is handled too below
  PcgScratch scratch;
  const PcgResult r = preconditionedCg(SymmetricCsr::fromUpper(now.pattern), now.values, *solver, b.data(), x.data(), 2, 1e-10, 50, scratch);
  ASSERT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.worstResidual, 1e-10);
  auto exact = makeCholmodSolver();
  exact->analyze(now.pattern);
  ASSERT_TRUE(exact->factorize(now.values));
  exact->solve(b.data(), direct.data(), 2);
  for (int i = 0; i < 160; ++i) EXPECT_NEAR(x[i], direct[i], 1e-9 * (1 + std::abs(direct[i]))) << i;
  // too few iterations: reported, not hidden
  const PcgResult capped = preconditionedCg(SymmetricCsr::fromUpper(now.pattern), now.values, *solver, b.data(), x.data(), 2, 1e-14, 1, scratch);
  EXPECT_FALSE(capped.converged);
  EXPECT_GT(capped.worstResidual, 1e-14);
  // a zero right-hand side gives zero, at once
  std::vector<double> zero(80, 0.0), x0(80, 1.0);
  const PcgResult z = preconditionedCg(SymmetricCsr::fromUpper(now.pattern), now.values, *solver, zero.data(), x0.data(), 1, 1e-10, 5, scratch);
  EXPECT_TRUE(z.converged);
  for (double v : x0) EXPECT_EQ(v, 0.0);
}

// A warm start: from the exact solution no iteration is needed; from a guess near it fewer than from M^-1 b,
// to the same answer within the tolerance.
TEST(Pcg, WarmStartFromANearbySolutionTakesFewerIterations) {
  const Banded m = banded(80, 2.0);
  auto jacobi = makeBlockJacobi(1);
  jacobi->analyze(m.pattern);
  ASSERT_TRUE(jacobi->factorize(m.values));
  const SymmetricCsr csr = SymmetricCsr::fromUpper(m.pattern);
  std::vector<double> b(160), cold(160), direct(160);
  for (int i = 0; i < 160; ++i) b[i] = (i < 80) ? 1.0 + 0.01 * i : std::cos(0.2 * i);
  PcgScratch scratch;
  const PcgResult c = preconditionedCg(csr, m.values, *jacobi, b.data(), cold.data(), 2, 1e-10, 500, scratch);
  ASSERT_TRUE(c.converged);
  auto exact = makeCholmodSolver();
  exact->analyze(m.pattern);
  ASSERT_TRUE(exact->factorize(m.values));
  exact->solve(b.data(), direct.data(), 2);
  std::vector<double> atSolution = direct;
  const PcgResult none = preconditionedCg(csr, m.values, *jacobi, b.data(), atSolution.data(), 2, 1e-10, 500, scratch, true);
  EXPECT_TRUE(none.converged);
  EXPECT_EQ(none.iterations, 0);
  std::vector<double> near = direct;
  for (int i = 0; i < 160; ++i) near[i] *= 1 + 1e-4 * std::sin(1.3 * i);
  const PcgResult warm = preconditionedCg(csr, m.values, *jacobi, b.data(), near.data(), 2, 1e-10, 500, scratch, true);
  ASSERT_TRUE(warm.converged);
  EXPECT_LT(warm.iterations, c.iterations);
  for (int i = 0; i < 160; ++i) EXPECT_NEAR(near[i], direct[i], 1e-8 * (1 + std::abs(direct[i]))) << i;
}

// Block Jacobi (engine/linalg/block_jacobi.h): exact on a block-diagonal matrix, refuses a block that is not
// positive definite.
TEST(BlockJacobi, InvertsABlockDiagonalMatrixExactly) {
  SparsePattern pattern;  // two 3 x 3 blocks, upper triangle
  pattern.n = 6;
  pattern.colptr = {0, 1, 3, 6, 7, 9, 12};
  pattern.rowidx = {0, 0, 1, 0, 1, 2, 3, 3, 4, 3, 4, 5};
  std::vector<double> values = {4, 1, 5, 0.5, -1, 6, 3, 0.2, 2, 0.1, 0.3, 7};
  auto bj = makeBlockJacobi(3), exact = makeDenseSolver();
  bj->analyze(pattern);
  exact->analyze(pattern);
  ASSERT_TRUE(bj->factorize(values));
  ASSERT_TRUE(exact->factorize(values));
  const std::vector<double> b = {1, -2, 3, 0.5, 0.25, -4, 2, 2, 2, 1, 0, -1};
  std::vector<double> x(12), y(12);
  bj->solve(b.data(), x.data(), 2);
  exact->solve(b.data(), y.data(), 2);
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(x[i], y[i], 1e-14 * (1 + std::abs(y[i]))) << i;
  values[5] = -6;  // the first block is no longer positive definite
  EXPECT_FALSE(bj->factorize(values));
  EXPECT_THROW(makeBlockJacobi(4), std::logic_error);
  SparsePattern odd = pattern;
  odd.n = 5;
  EXPECT_THROW(makeBlockJacobi(3)->analyze(odd), std::logic_error);
}

namespace {
// Block Jacobi seen as a preconditioner that couples all rows: conjugate gradients take the unfused path.
class Opaque final : public LinearSolver {
 public:
  explicit Opaque(std::unique_ptr<LinearSolver> inner) : inner_(std::move(inner)) {}
  void analyze(const SparsePattern& p) override { inner_->analyze(p); }
  bool factorize(const std::vector<double>& v) override { return inner_->factorize(v); }
  void solve(const double* rhs, double* x, int ncols) override { inner_->solve(rhs, x, ncols); }
  std::string name() const override { return "opaque"; }

 private:
  std::unique_ptr<LinearSolver> inner_;
};
}  // namespace

// The block-local path (z = M^-1 r inside the update pass) and the general one (a whole solve, then r.z)
// give the same bits, on a 3D resistance matrix with its 6 x 6 blocks; CHOLMOD offers no row solve.
TEST(BlockJacobi, FusedPreconditionerGivesTheSameBitsAsTheGeneralPath) {
  const fixture::Resistance m = fixture::squeezedResistance3D(120);
  const SparsePattern& pattern = m.pattern;
  const SymmetricCsr csr = SymmetricCsr::fromUpper(pattern, 6);
  const int n = pattern.n;
  std::vector<double> b(2 * n);
  for (int i = 0; i < 2 * n; ++i) b[i] = std::cos(0.21 * i) + (i < n ? 0.3 : -0.1);
  auto fused = makeBlockJacobi(6);
  Opaque general(makeBlockJacobi(6));
  EXPECT_EQ(fused->localBlock(), 6);
  EXPECT_EQ(general.localBlock(), 0);
  EXPECT_THROW(general.solveRows(b.data(), b.data(), 0, 6), std::logic_error);
  std::vector<double> x[2];
  int iterations[2];
  LinearSolver* which[2] = {fused.get(), &general};
  for (int k = 0; k < 2; ++k) {
    which[k]->analyze(pattern);
    ASSERT_TRUE(which[k]->factorize(m.values));
    PcgScratch scratch;
    x[k].resize(2 * n);
    const PcgResult r = preconditionedCg(csr, m.values, *which[k], b.data(), x[k].data(), 2, 1e-10, 2000, scratch);
    ASSERT_TRUE(r.converged);
    EXPECT_GT(r.iterations, 10);
    iterations[k] = r.iterations;
  }
  EXPECT_EQ(iterations[0], iterations[1]);
  for (int i = 0; i < 2 * n; ++i) ASSERT_EQ(x[0][i], x[1][i]) << i;
}

TEST(BlockJacobi, ConjugateGradientsReachTheDirectSolutionWithTheSameBitsAtAnyThreadCount) {
  const int n = 6000;  // several reduction chunks
  const Banded m = banded(n, 1.5);
  const SymmetricCsr csr = SymmetricCsr::fromUpper(m.pattern);
  std::vector<double> b(2 * n), direct(2 * n);
  for (int i = 0; i < 2 * n; ++i) b[i] = std::sin(0.37 * i) + (i < n ? 0.5 : -0.2);
  auto exact = makeCholmodSolver();
  exact->analyze(m.pattern);
  ASSERT_TRUE(exact->factorize(m.values));
  exact->solve(b.data(), direct.data(), 2);
  std::vector<double> x[2];
  for (int threads : {1, 2}) {
    const ThreadLimit limit(threads);
    auto bj = makeBlockJacobi(1);
    bj->analyze(m.pattern);
    ASSERT_TRUE(bj->factorize(m.values));
    PcgScratch scratch;
    x[threads - 1].resize(2 * n);
    const PcgResult r = preconditionedCg(csr, m.values, *bj, b.data(), x[threads - 1].data(), 2, 1e-12, 500, scratch);
    ASSERT_TRUE(r.converged);
    EXPECT_GT(r.iterations, 3);
    EXPECT_LE(r.worstResidual, 1e-12);
  }
  for (int i = 0; i < 2 * n; ++i) {
    ASSERT_EQ(x[0][i], x[1][i]) << "entry " << i << ": not the same bits at 1 and 2 threads";
    EXPECT_NEAR(x[0][i], direct[i], 1e-10 * (1 + std::abs(direct[i]))) << i;
  }
}

// In a 3D run: conjugate gradients, preconditioned by block Jacobi or by block DILU, give the Cholesky
// velocities to the tolerance, without a factorisation; a solve capped below its need is redone by Cholesky
// in the same evaluation.
TEST(BlockJacobi, RunVelocitiesMatchCholeskyAndAMissedSolveFallsBack) {
  const Packing p = fixture::squeezedPacking(3, 200, 0.56, 0.99);
  Model m;
  m.friction = true;
  m.frictionLaw.mu = 1;
  const FlowControl flow{true, 10.0 / (6 * M_PI), 0};
  for (bool dilu : {false, true}) {
    SCOPED_TRACE(dilu ? "DILU" : "block Jacobi");
    Dynamics<6> cg(p, m, makeCholmodSolver(), 0.1), capped(p, m, makeCholmodSolver(), 0.1),
        direct(p, m, makeCholmodSolver(), 0.1);
    cg.setIterativeSolve(IterativeSolve{true, dilu, 1e-12, 2000});
    capped.setIterativeSolve(IterativeSolve{true, dilu, 1e-12, 2});
    for (int step = 0; step < 3; ++step) {
      const Evaluation a = cg.evaluate(flow), c = capped.evaluate(flow), b = direct.evaluate(flow);
      ASSERT_TRUE(a.ok && b.ok && c.ok);
      EXPECT_NEAR(a.shearRate, b.shearRate, 1e-9 * std::abs(b.shearRate)) << "step " << step;
      EXPECT_NEAR(c.shearRate, b.shearRate, 1e-12 * std::abs(b.shearRate)) << "step " << step;
      double worst = 0, fallbackWorst = 0, scale = 0;
      for (int i = 0; i < p.size(); ++i) {
        worst = std::max(worst, (cg.nonAffineVelocity()[i] - direct.nonAffineVelocity()[i]).norm());
        fallbackWorst = std::max(fallbackWorst, (capped.nonAffineVelocity()[i] - direct.nonAffineVelocity()[i]).norm());
        scale = std::max(scale, direct.nonAffineVelocity()[i].norm());
      }
      EXPECT_LT(worst, 1e-8 * scale) << "step " << step;
      EXPECT_LT(fallbackWorst, 1e-12 * scale) << "step " << step;
      const double dt = 1e-3 / std::max(b.maxSpeed, std::abs(b.shearRate));
      cg.advance(dt, b.shearRate);  // the same trajectory for all three
      capped.advance(dt, b.shearRate);
      direct.advance(dt, b.shearRate);
    }
    EXPECT_EQ(cg.solverCounts().factorisations, 0);
    EXPECT_EQ(cg.solverCounts().iterativeSolves, 3);
    EXPECT_EQ(cg.solverCounts().fallbacks, 0);
    EXPECT_GT(cg.solverCounts().iterations, 3 * 5);
    EXPECT_EQ(capped.solverCounts().fallbacks, 3);
    EXPECT_EQ(capped.solverCounts().factorisations, 3);
  }
}

// serialBeside (engine/core/parallel.h): both jobs run once at 1, 2 and 3 threads, the serial one on the
// caller; a job that throws reaches the caller, and nothing hangs.
TEST(SerialBeside, BothJobsRunAtAnyThreadCountAndAThrowEndsTheWait) {
  for (int threads : {1, 2, 3}) {
    const ThreadLimit limit(threads);
    {
      for (int trial = 0; trial < 50; ++trial) {
        std::atomic<int> ran{0};
        const std::thread::id caller = std::this_thread::get_id();
        std::thread::id serialThread;
        serialBeside(
            [&] {
              volatile double x = 0;
              for (int i = 0; i < 20000; ++i) x = x + 1e-9 * i;
              serialThread = std::this_thread::get_id();
              ran += 1;
            },
            [&] { ran += 10; });
        ASSERT_EQ(ran.load(), 11) << threads << " threads";
        ASSERT_EQ(serialThread, caller) << "the serial job keeps the caller's core (and its cache)";
        EXPECT_THROW(serialBeside([] { throw std::runtime_error("solve failed"); }, [] {}), std::runtime_error);
        EXPECT_THROW(serialBeside([] {}, [] { throw std::runtime_error("contact forces failed"); }),
                     std::runtime_error);
      }
    }
  }
}
