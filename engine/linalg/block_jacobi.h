// The block-Jacobi preconditioner of conjugate gradients (solver.linear = "cg", engine/linalg/pcg.h): the inverse
// of each particle's D x D diagonal block of R_FU, behind the solver interface. Its solve applies that
// approximate inverse; it is not a solution of the whole system.
#pragma once
#include <memory>

#include "engine/linalg/solver.h"

namespace thicket {

// block: unknowns per particle (3 in 2D, 6 in 3D); the pattern's size must be a multiple of it.
std::unique_ptr<LinearSolver> makeBlockJacobi(int block);

}  // namespace thicket
