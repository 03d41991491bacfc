// Micro benchmarks per kernel and one whole step, on S2 and S3 (bench/scenes.h). Argument: dimension.
#include <benchmark/benchmark.h>

#include "engine/linalg/block_jacobi.h"
#include "engine/physics/dynamics.h"
#include "engine/physics/forces.h"
#include "engine/linalg/dilu_cg.h"
#include "engine/linalg/pcg.h"
#include "engine/physics/neighbors.h"
#include "engine/physics/stress.h"
#include "scenes.h"

using namespace thicket;

namespace {

PairCriterion criterion() {
  PairCriterion c;
  c.rangeFactor = 2.5;
  c.skin = 0.5;
  return c;
}

void CellList(benchmark::State& st) {
  const Packing& p = bench::scenePacking(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(buildCells(p.box, p.position, 4.0));
}

void PairListBuild(benchmark::State& st) {
  const Packing& p = bench::scenePacking(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(buildPairList(p.box, p.position, p.radius, criterion()));
}

void PairUpdate(benchmark::State& st) {
  const Packing& p = bench::scenePacking(static_cast<int>(st.range(0)));
  PairSet s;
  installPairList(s, buildPairList(p.box, p.position, p.radius, criterion()), p.radius);
  Model m;
  for (auto _ : st) updatePairs(s, p.box, p.position, p.radius, m);
  st.counters["pairs"] = s.size();
}

// The scene's pairs, listed and updated at the default model.
PairSet updatedPairs(const Packing& p, const Model& m) {
  PairSet s;
  installPairList(s, buildPairList(p.box, p.position, p.radius, criterion()), p.radius);
  updatePairs(s, p.box, p.position, p.radius, m);
  return s;
}

// The stress split (engine/physics/stress.cpp) over the scene's pairs, with made-up column velocities (the cost
// does not depend on their values).
void StressSum(benchmark::State& st) {
  const Packing& p = bench::scenePacking(static_cast<int>(st.range(0)));
  const Model m;
  const PairSet s = updatedPairs(p, m);
  ColumnVelocities v;
  v.resize(p.size());
  for (int i = 0; i < p.size(); ++i) {
    v.uC[i] = Vec3(1e-3 * (i % 7), 0, -1e-3 * (i % 5));
    v.uR[i] = Vec3(0.1 * (i % 3), 0, 0.05);
    v.wC[i] = v.wR[i] = Vec3(0, 1e-2 * (i % 11), 0);
  }
  for (auto _ : st) benchmark::DoNotOptimize(stressSplit(s, p.box, p.position, p.radius, m, v, p.fraction()));
  st.counters["pairs"] = s.size();
}

// The x z stress functional between records (engine/physics/stress.h): built from the scene's pairs (beside the
// factorisation in a run), then dotted with two made-up solution columns (after the solve).
template <int D>
void ShearFunctionalOf(benchmark::State& st, bool build) {
  const Packing& p = bench::scenePacking(static_cast<int>(st.range(0)));
  const Model m;
  const PairSet s = updatedPairs(p, m);
  ShearFunctional f;
  buildShearFunctional<D>(s, p.box, p.position, p.radius, m, f);
  std::vector<double> x(2 * D * p.size());
  for (std::size_t q = 0; q < x.size(); ++q) x[q] = 1e-3 * static_cast<double>(q % 13);
  for (auto _ : st) {
    if (build) {
      buildShearFunctional<D>(s, p.box, p.position, p.radius, m, f);
      benchmark::DoNotOptimize(f.hydro.data());
    } else {
      benchmark::DoNotOptimize(shearStress(f, x.data(), x.data() + D * p.size(), D * p.size(), p.box, m, p.fraction()));
    }
  }
  st.counters["pairs"] = s.size();
}
void ShearFunctionalBuild(benchmark::State& st) { st.range(0) == 2 ? ShearFunctionalOf<3>(st, true) : ShearFunctionalOf<6>(st, true); }
void ShearFunctionalDot(benchmark::State& st) { st.range(0) == 2 ? ShearFunctionalOf<3>(st, false) : ShearFunctionalOf<6>(st, false); }

// Conjugate gradients (solver.linear = "cg", at the run default tolerance) on the scene's own two right-hand
// sides, preconditioned by block Jacobi or (dilu) by block DILU through Eisenstat's trick; cold starts.
template <int D>
struct CgSolve {
  std::vector<double> b, x;
  SymmetricCsr csr;
  std::unique_ptr<LinearSolver> jacobi = makeBlockJacobi(D);
  std::unique_ptr<DiluConjugateGradients> dilu = makeDiluConjugateGradients(D);
  PcgScratch scratch;
  bool useDilu;

  CgSolve(const Dynamics<D>& dyn, bool withDilu) : useDilu(withDilu) {
    const Packing& p = dyn.packing();
    const int n = p.size(), m = D * n;
    WrenchBuffer contact, rate;
    pairWrenches(dyn.pairs(), p.box, p.position, p.radius, dyn.model(), contact, rate);
    b.resize(2 * m);
    x.resize(2 * m);
    gatherRightHandSide<D>(dyn.pairs(), contact, n, b.data());
    gatherRightHandSide<D>(dyn.pairs(), rate, n, b.data() + m);
    csr = SymmetricCsr::fromUpper(dyn.layout().pattern, D);
    jacobi->analyze(dyn.layout().pattern);
    dilu->analyze(csr);
  }
  int run(const std::vector<double>& values) {
    if (useDilu) {
      dilu->factorize(values);
      std::fill(x.begin(), x.end(), 0.0);
      return dilu->solve(b.data(), x.data(), 2, IterativeSolve{}.tolerance, 5000, false).iterations;
    }
    jacobi->factorize(values);
    return preconditionedCg(csr, values, *jacobi, b.data(), x.data(), 2, IterativeSolve{}.tolerance, 5000, scratch).iterations;
  }
};

template <int D>
void WithDynamics(benchmark::State& st, int what) {
  const Packing& p = bench::scenePacking(D == 3 ? 2 : 3);
  CholmodOptions o;  // the run defaults: run.pair_skin, solver.ordering "auto" and solver.supernode_relax
  if (D == 3) {      // 2D: nested dissection, relax 1.5
    o.ordering = "nesdis";
    o.relax = 1.5;
  }
  Dynamics<D> dyn(p, Model{}, makeCholmodSolver(o), D == 3 ? 0.2 : 0.1);
  dyn.assemble();
  dyn.factorize();
  std::vector<double> rhs(2 * D * p.size(), 1.0), x;
  std::unique_ptr<CgSolve<D>> cg;
  if (what == 5 || what == 6) cg = std::make_unique<CgSolve<D>>(dyn, what == 6);
  for (auto _ : st) {
    switch (what) {
      case 5:
      case 6: st.counters["iterations"] = cg->run(dyn.matrixValues()); break;
      case 0: dyn.assemble(); break;
      case 1: makeCholmodSolver(o)->analyze(dyn.layout().pattern); break;
      case 2: dyn.factorize(); break;
      case 3: dyn.solve(rhs, x, 2); break;
      default: {
        const Evaluation e = dyn.evaluate(FlowControl{true, 10.0 / (6 * M_PI), 0});
        dyn.advance(1e-3 / std::max(e.maxSpeed, std::abs(e.shearRate)), e.shearRate);
      }
    }
  }
  st.counters["nnz"] = dyn.layout().pattern.nnz();
}

}  // namespace



void Assembly(benchmark::State& st) { st.range(0) == 2 ? WithDynamics<3>(st, 0) : WithDynamics<6>(st, 0); }
void CholmodAnalyse(benchmark::State& st) { st.range(0) == 2 ? WithDynamics<3>(st, 1) : WithDynamics<6>(st, 1); }
void CholmodFactorise(benchmark::State& st) { st.range(0) == 2 ? WithDynamics<3>(st, 2) : WithDynamics<6>(st, 2); }
void CholmodSolve(benchmark::State& st) { st.range(0) == 2 ? WithDynamics<3>(st, 3) : WithDynamics<6>(st, 3); }
void BlockJacobiCg(benchmark::State& st) { st.range(0) == 2 ? WithDynamics<3>(st, 5) : WithDynamics<6>(st, 5); }
void DiluCg(benchmark::State& st) { st.range(0) == 2 ? WithDynamics<3>(st, 6) : WithDynamics<6>(st, 6); }
void WholeStep(benchmark::State& st) { st.range(0) == 2 ? WithDynamics<3>(st, 4) : WithDynamics<6>(st, 4); }

// The S2 factorisation against the fill: pair-list skin (argument 0, in tenths of a; its idle pairs are
// explicit zeros of the pattern) and ordering (argument 1: 0 CHOLMOD's default, AMD; 1 nested dissection).
// bench/README.md, "sixth pass" (relax 1, as its table). Counters: nnz(L), listed pairs; the symbolic analysis
// is not timed.
void CholmodFactoriseFill(benchmark::State& st) {
  CholmodOptions o;
  o.ordering = st.range(1) == 1 ? "nesdis" : "default";
  Dynamics<3> dyn(bench::scenePacking(2), Model{}, makeCholmodSolver(o), 0.1 * static_cast<double>(st.range(0)));
  dyn.assemble();
  for (auto _ : st) dyn.factorize();
  st.counters["nnzL"] = dyn.factorNonzeros();
  st.counters["pairs"] = dyn.pairs().size();
}

#define SCENES ->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond)
BENCHMARK(CellList) SCENES;
BENCHMARK(PairListBuild) SCENES;
BENCHMARK(PairUpdate) SCENES;
BENCHMARK(Assembly) SCENES;
BENCHMARK(StressSum) SCENES;
BENCHMARK(ShearFunctionalBuild) SCENES;
BENCHMARK(ShearFunctionalDot) SCENES;
BENCHMARK(CholmodAnalyse) SCENES;
BENCHMARK(CholmodFactorise) SCENES;
BENCHMARK(CholmodSolve) SCENES;
BENCHMARK(BlockJacobiCg) SCENES;
BENCHMARK(DiluCg) SCENES;
BENCHMARK(WholeStep) SCENES;
BENCHMARK(CholmodFactoriseFill)->ArgsProduct({{5, 3, 2, 1, 0}, {0, 1}})->Unit(benchmark::kMillisecond);
