#include "engine/app/threads.h"

#include "engine/core/thread_environment.h"
#include "engine/linalg/openmp_inline.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace thicket {
namespace {

int optionValue(int argc, char** argv, const char* name) {
  const std::size_t len = std::strlen(name);
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], name) == 0 && k + 1 < argc) return std::atoi(argv[k + 1]);
    if (std::strncmp(argv[k], name, len) == 0 && argv[k][len] == '=') return std::atoi(argv[k] + len + 1);
  }
  return 0;
}

}  // namespace

ThreadBudget settleThreadEnvironment(int argc, char** argv) {
  ThreadBudget b;
  b.kernels = optionValue(argc, argv, "--threads");
  if (b.kernels <= 0) b.kernels = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  b.solver = std::max(1, optionValue(argc, argv, "--solver-threads"));
  setOpenmpInline(b.solver == 1 || !blasUsesOpenmp());
  if (std::getenv(kSettledVariable)) return b;
  const std::string t = std::to_string(b.solver);
  std::string set;  // the variables set here (not exported by the user), for forgetSettledThreadEnvironment
  for (const char* name : {"OMP_THREAD_LIMIT", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS"}) {
    if (std::getenv(name)) continue;
    setenv(name, t.c_str(), 1);
    set += std::string(set.empty() ? "" : ",") + name;
  }
  setenv(kSettledVariable, set.empty() ? "," : set.c_str(), 1);
  execv("/proc/self/exe", argv);
  return b;  // exec failed: run on with what the runtime already has
}

}  // namespace thicket
