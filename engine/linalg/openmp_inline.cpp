#include "engine/linalg/openmp_inline.h"

#include <dlfcn.h>

#include <atomic>
#include <string>

namespace {

std::atomic<bool> inlineRegions{false};

using ParallelEntry = void (*)(void (*)(void*), void*, unsigned, unsigned);

ParallelEntry libgompParallel() {
  static const ParallelEntry real = reinterpret_cast<ParallelEntry>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  return real;
}

}  // namespace

// GCC lowers `#pragma omp parallel [for]` to GOMP_parallel(body, data, threads, flags). Inside the body,
// omp_get_num_threads() is 1 and omp_get_thread_num() 0 outside a team, so a worksharing loop runs whole.
extern "C" void GOMP_parallel(void (*body)(void*), void* data, unsigned threads, unsigned flags) {
  if (inlineRegions.load(std::memory_order_relaxed)) {
    body(data);
    return;
  }
  const ParallelEntry real = libgompParallel();
  if (real) {
    real(body, data, threads, flags);
  } else {
    body(data);  // no libgomp in the process: a team of one
  }
}

namespace thicket {

bool blasUsesOpenmp() {
  // OpenBLAS says how it was built: 0 sequential, 1 its own pthreads, 2 OpenMP. Another BLAS: assume OpenMP.
  using Query = int (*)();
  const auto query = reinterpret_cast<Query>(dlsym(RTLD_DEFAULT, "openblas_get_parallel"));
  return !query || query() == 2;
}

void setOpenmpInline(bool on) { inlineRegions.store(on, std::memory_order_relaxed); }
bool openmpInline() { return inlineRegions.load(std::memory_order_relaxed); }

std::string openmpRegionsPath() {
  using Entry = void (*)(void (*)(void*), void*, unsigned, unsigned);
  const auto resolved = reinterpret_cast<Entry>(dlsym(RTLD_DEFAULT, "GOMP_parallel"));
  if (resolved != &GOMP_parallel) return "libgomp's (this program's GOMP_parallel is not the one resolved)";
  if (!openmpInline()) return "libgomp's (through this program's GOMP_parallel: several solver threads, BLAS on OpenMP)";
  return "inline (this program's GOMP_parallel)";
}

}  // namespace thicket
