// Keeps freed memory in the process: CHOLMOD allocates and frees its supernodal workspace at every
// factorisation; with glibc's defaults large blocks go back to the kernel and come back as page faults
// (20 % of an S2 run in perf, docs/performance.md). Raising the mmap and trim thresholds avoids that.
#pragma once

namespace thicket {

void keepFreedMemory();

}  // namespace thicket
