// Conjugate gradients preconditioned by block DILU through Eisenstat's trick (solver.preconditioner = "dilu";
// docs/performance.md, the 3D solve). With A = L + D + L^T split into particle blocks, the preconditioner is
// M = (P + L) P^-1 (P + L^T), its pivots P_i = A_ii - sum_{j<i} A_ij P_j^-1 A_ji: the coupling of every pair,
// so the stiff normal lubrication of pairs near contact, is inside it (on a tree of pairs M = A). CG on A with
// M is CG on E^-1 A E^-T (E = P + L) with the block-diagonal preconditioner P, and Eisenstat's identity
// E^-1 A E^-T v = t + E^-1 (v + (D - 2P) t), t = E^-T v, makes that product one backward and one forward sweep
// over the blocks: about the cost of one product with A, where block Jacobi needs three times the iterations.
// The sweeps are serial and in a fixed order, the same bits at any thread count. A column stops when
// ||b - A x|| <= tolerance ||b||, confirmed with A itself.
#pragma once
#include <memory>

#include "engine/linalg/pcg.h"

namespace thicket {

class DiluConjugateGradients {
 public:
  virtual ~DiluConjugateGradients() = default;
  // The matrix's pattern, both triangles in blocks (kept by reference until the next analyze).
  virtual void analyze(const SymmetricCsr& a) = 0;
  // The pivots of the upper-triangle values on that pattern; false if one is not positive definite.
  virtual bool factorize(const std::vector<double>& upperValues) = 0;
  // A x = b for ncols (1 or 2) columns, n x ncols column-major; from x as given when startFromX, else from 0.
  virtual PcgResult solve(const double* b, double* x, int ncols, double tolerance, int maxIterations,
                          bool startFromX) = 0;
};

// block: unknowns per particle (1, 3 or 6).
std::unique_ptr<DiluConjugateGradients> makeDiluConjugateGradients(int block);

}  // namespace thicket
