// CHOLMOD's OpenMP regions, run inline. Debian's CHOLMOD opens an OpenMP parallel region per supernode
// (clearing maps, scattering, zeroing) with num_threads(4). Even capped at one thread, libgomp builds a
// team and wakes all waiters with a futex system call at the end of each region: about 4 000 system
// calls per S2 factorisation, a third of its time (bench/README.md). With inline regions switched on, this
// program's own GOMP_parallel (the one entry point libcholmod imports) calls the region's body on the
// calling thread, as a team of one, which the OpenMP standard permits for any region. Switched off, it
// forwards to libgomp. The parallelism CHOLMOD has is in BLAS (OpenBLAS's own threads), not here.
#pragma once

namespace thicket {

// On for the rest of the process. thicket turns it on with one solver thread, and with more when BLAS
// threads by itself (OpenBLAS's pthreads build, Debian's default), since BLAS then holds all the parallelism.
void setOpenmpInline(bool on);
// True when the BLAS in the process threads through OpenMP (or is not OpenBLAS, so it might).
bool blasUsesOpenmp();
bool openmpInline();

}  // namespace thicket
