#include "engine/linalg/allocator.h"

#include <malloc.h>

namespace thicket {

void keepFreedMemory() {
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);   // glibc's largest on 64-bit: blocks below 32 MiB use the heap
  mallopt(M_TRIM_THRESHOLD, 1024 * 1024 * 1024);  // and freed heap memory stays mapped
}

}  // namespace thicket
