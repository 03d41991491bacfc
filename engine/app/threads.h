// Thread budget. TBB runs the kernels on --threads N (default: all cores). CHOLMOD's OpenMP regions and
// BLAS get --solver-threads M (default 1: on 2 cores a 2-thread CHOLMOD factorisation of these matrices
// measured 1.3-2x slower than 1 thread, docs/performance.md), so 2 threads are never 4.
// Debian's CHOLMOD opens OpenMP regions of 4 threads whatever OMP_NUM_THREADS says; only OMP_THREAD_LIMIT
// caps them, and only if set before the OpenMP runtime starts: the program re-executes itself once with
// OMP_THREAD_LIMIT and OPENBLAS_NUM_THREADS set (values the user exported are kept). With one solver
// thread, or a BLAS with its own threads, the regions run inline instead (engine/linalg/openmp_inline.h).
#pragma once

namespace thicket {

struct ThreadBudget {
  int kernels = 1;  // TBB
  int solver = 1;   // CHOLMOD OpenMP and BLAS
};

// Reads --threads and --solver-threads from argv. May not return (re-exec).
ThreadBudget settleThreadEnvironment(int argc, char** argv);

}  // namespace thicket
