// Whether the processor runs AVX2: the kernels that have an AVX2 build (without fused multiply-adds, so the
// same bits as the plain one: engine/linalg/pcg.cpp, engine/linalg/dilu_cg.cpp) take it then.
#pragma once

namespace thicket {

inline bool hasAvx2() {
#if defined(__GNUC__) && defined(__x86_64__)
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

}  // namespace thicket
