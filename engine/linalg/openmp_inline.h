// This program's GOMP_parallel, which takes the place of libgomp's for libcholmod.
// - Replaces: GOMP_parallel, the one OpenMP entry point Debian's libcholmod imports (GCC lowers every
//   `#pragma omp parallel` to it). The definition in the program wins over libgomp's at symbol resolution.
// - Why: CHOLMOD opens a parallel region per supernode (clearing maps, scattering, zeroing) with
//   num_threads(4); even capped at one thread, libgomp builds a team and ends each region with a futex
//   wake-all, about 4 000 system calls per S2 factorisation, a third of its time.
// - What it does: with inline regions on, the region's body runs once on the calling thread, a team of one,
//   which the OpenMP standard permits for any region; off, it forwards to libgomp's. CHOLMOD's parallelism
//   is in BLAS (OpenBLAS's own threads), not in these regions.
// - Gain: the S2 factorisation 1.48-1.49x faster, a whole S2 step 1.31-1.33x (1 thread, two alternating
//   rounds; docs/performance.md), the same bits.
// - If a library update breaks it: OpenmpInline.RegionRunsOnceOnTheCallingThread and
//   OpenmpInline.FactorIsBitIdenticalToLibgomps (tests/test_solver.cpp) fail, and scene.resolved.toml says
//   "libgomp's" (openmpRegionsPath below) where it said "inline".
#pragma once
#include <string>

namespace thicket {

// On for the rest of the process. thicket turns it on with one solver thread, and with more when BLAS
// threads by itself (OpenBLAS's pthreads build, Debian's default), since BLAS then holds all the parallelism.
void setOpenmpInline(bool on);
// True when the BLAS in the process threads through OpenMP (or is not OpenBLAS, so it might).
bool blasUsesOpenmp();
bool openmpInline();
// The startup check, for scene.resolved.toml: which GOMP_parallel the process resolves and whether the
// regions run inline ("inline (this program's GOMP_parallel)", "libgomp's (...)").
std::string openmpRegionsPath();

}  // namespace thicket
