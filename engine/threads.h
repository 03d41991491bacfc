// Thread budget: TBB, CHOLMOD's OpenMP and BLAS share one --threads count, so 2 threads are never 4.
// Debian's CHOLMOD opens OpenMP regions of 4 threads whatever OMP_NUM_THREADS says; only OMP_THREAD_LIMIT
// caps them, and only if set before the OpenMP runtime starts: the program re-executes itself once with
// OMP_THREAD_LIMIT and OPENBLAS_NUM_THREADS set (a user's own values are kept).
#pragma once

namespace thicket {

// Reads --threads N from argv (0 or absent: all cores). May not return (re-exec).
int settleThreadEnvironment(int argc, char** argv);

}  // namespace thicket
