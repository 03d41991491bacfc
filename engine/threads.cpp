#include "engine/threads.h"

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

namespace thicket {

int settleThreadEnvironment(int argc, char** argv) {
  int threads = 0;
  for (int k = 1; k < argc; ++k) {
    const char* a = argv[k];
    if (std::strcmp(a, "--threads") == 0 && k + 1 < argc) threads = std::atoi(argv[k + 1]);
    else if (std::strncmp(a, "--threads=", 10) == 0) threads = std::atoi(a + 10);
  }
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (std::getenv("THICKET_THREADS_SETTLED")) return threads;
  const std::string t = std::to_string(threads);
  setenv("OMP_THREAD_LIMIT", t.c_str(), 0);
  setenv("OMP_NUM_THREADS", t.c_str(), 0);
  setenv("OPENBLAS_NUM_THREADS", t.c_str(), 0);
  setenv("THICKET_THREADS_SETTLED", "1", 1);
  execv("/proc/self/exe", argv);
  return threads;  // exec failed: run on with what the runtime already has
}

}  // namespace thicket
