// Google Benchmark main that first caps TBB, CHOLMOD's OpenMP and BLAS threads with --threads N.
#include <benchmark/benchmark.h>

#include <cstring>
#include <vector>

#include "engine/linalg/allocator.h"
#include "engine/core/parallel.h"
#include "engine/app/threads.h"

int main(int argc, char** argv) {
  const int threads = thicket::settleThreadEnvironment(argc, argv).kernels;
  thicket::keepFreedMemory();
  std::vector<char*> rest;  // drop --threads N before Google Benchmark parses the flags
  for (int k = 0; k < argc; ++k) {
    if (std::strcmp(argv[k], "--threads") == 0 || std::strcmp(argv[k], "--solver-threads") == 0) { ++k; continue; }
    if (std::strncmp(argv[k], "--threads=", 10) == 0 || std::strncmp(argv[k], "--solver-threads=", 17) == 0) continue;
    rest.push_back(argv[k]);
  }
  int n = static_cast<int>(rest.size());
  const thicket::ThreadLimit limit(threads);
  benchmark::AddCustomContext("threads", std::to_string(threads));
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
