// What the machine charges for sharing: the round trip of one cache line between two cores (a ping-pong on
// one atomic flag, threads pinned to the first two CPUs). The S2 kernels pass their data between threads
// every loop, so this bounds their scaling (bench/README.md, "seventh pass": 447-528 ns on the 2-core VM).
// And what the BLAS charges for two callers at once (bench/README.md, "eighth pass").
#include <benchmark/benchmark.h>
#include <dlfcn.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <thread>
#include <vector>

namespace {

bool pinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

void CoreToCoreRoundTrip(benchmark::State& st) {
  if (std::thread::hardware_concurrency() < 2) {
    st.SkipWithError("needs two CPUs");
    return;
  }
  constexpr int kTrips = 20000;
  alignas(64) std::atomic<long> flag{0};
  std::atomic<bool> stop{false};
  std::thread other([&] {
    pinTo(1);
    long seen = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const long v = flag.load(std::memory_order_acquire);
      if (v != seen && (v & 1)) {  // an odd value from the caller: answer with the next even one
        flag.store(v + 1, std::memory_order_release);
        seen = v + 1;
      }
    }
  });
  cpu_set_t before;
  pthread_getaffinity_np(pthread_self(), sizeof before, &before);
  pinTo(0);
  long v = 0;
  for (auto _ : st) {
    for (int k = 0; k < kTrips; ++k) {
      flag.store(v + 1, std::memory_order_release);
      while (flag.load(std::memory_order_acquire) != v + 2) {
      }
      v += 2;
    }
  }
  stop = true;
  other.join();
  pthread_setaffinity_np(pthread_self(), sizeof before, &before);
  st.SetItemsProcessed(st.iterations() * kTrips);
  st.counters["ns_per_round_trip"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * kTrips, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One dgemm of n x n by n x n per iteration, from one thread or from two at once (the BLAS CHOLMOD loaded,
// one BLAS thread as thicket_bench sets it). The real time is per call over both threads: callers that
// share nothing halve it. The 2D factorisation's BLAS calls are mostly this small; on the 2-core VM
// OpenBLAS's Haswell kernels serialise two callers and its Cooperlake kernels do not (bench/README.md).
using Dgemm = void (*)(const char*, const char*, const int*, const int*, const int*, const double*, const double*,
                       const int*, const double*, const int*, const double*, double*, const int*);

void DgemmFromConcurrentThreads(benchmark::State& st) {
  static const auto dgemm = reinterpret_cast<Dgemm>(dlsym(RTLD_DEFAULT, "dgemm_"));
  if (!dgemm) {
    st.SkipWithError("no dgemm_ in the process");
    return;
  }
  const int n = static_cast<int>(st.range(0));
  std::vector<double> a(n * n, 1.0), b(n * n, 0.5), c(n * n, 0.0);
  const double one = 1, zero = 0;
  for (auto _ : st) {
    dgemm("N", "T", &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c.data(), &n);
    benchmark::DoNotOptimize(c.data());
  }
}

}  // namespace

BENCHMARK(DgemmFromConcurrentThreads)->Arg(8)->Arg(32)->Arg(128)->Threads(1)->Threads(2)->UseRealTime();
BENCHMARK(CoreToCoreRoundTrip)->UseRealTime()->Unit(benchmark::kMillisecond);
