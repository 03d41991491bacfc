// The doorway to TBB's loops: every kernel's parallel loop goes through parallelFor. Normally a
// tbb::parallel_for over fixed-grain chunks. In a ThreadSanitizer build (THICKET_SANITIZE=thread) the chunks
// run on std::threads instead: Debian's libtbb is not instrumented, so TSan cannot see TBB's task hand-off
// and reports every capture as a race; with plain threads it checks the kernel bodies themselves.
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace thicket {

struct IndexRange {
  int lo, hi;
  int begin() const { return lo; }
  int end() const { return hi; }
};

// Caps the threads of every parallel loop while it lives (the command line's --threads, tests).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads) : control_(tbb::global_control::max_allowed_parallelism, threads) {}

 private:
  tbb::global_control control_;
};

// A job that runs beside the caller until wait() (serialBeside's side job; the pair list built ahead,
// engine/physics/list_ahead.h): a TBB task that an idle thread takes (at one thread, the caller runs it when it
// waits); in a ThreadSanitizer build a std::thread (see above). wait() rethrows what the job threw; the
// destructor waits too.
class BackgroundJob {
 public:
  BackgroundJob() = default;
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;
  ~BackgroundJob() {
    try {
      wait();
    } catch (...) {  // abandoned: what it threw does not matter
    }
  }
  template <class F>
  void run(F job) {
#if defined(__SANITIZE_THREAD__)
    thread_ = std::thread([this, job = std::move(job)] {
      try {
        job();
      } catch (...) {
        error_ = std::current_exception();
      }
    });
#else
    group_.run(std::move(job));
#endif
  }
  void wait() {
#if defined(__SANITIZE_THREAD__)
    if (thread_.joinable()) thread_.join();
    if (error_) {
      const std::exception_ptr e = error_;
      error_ = nullptr;
      std::rethrow_exception(e);
    }
#else
    group_.wait();
#endif
  }

 private:
#if defined(__SANITIZE_THREAD__)
  std::thread thread_;
  std::exception_ptr error_;
#else
  tbb::task_group group_;
#endif
};

// serial() on the calling thread and side() beside it as a TBB task, which the other thread takes (or the
// caller, after serial(), at one thread). The serial phase stays on the caller so that the factorisation
// and the solve after it run on the same core, with the factor in that core's cache (the S2 solve measured
// 1.1x faster than with tbb::parallel_invoke, which gave either job to either thread).
template <class F, class G>
void serialBeside(const F& serial, const G& side) {
  BackgroundJob other;
  other.run([&] { side(); });
  try {
    serial();
  } catch (...) {
    other.wait();  // side() reads the caller's frame: it ends before the exception leaves
    throw;
  }
  other.wait();  // rethrows an exception of side()
}

template <class Body>
void parallelFor(int begin, int end, int grain, const Body& body) {
#if defined(__SANITIZE_THREAD__)
  const int workers = static_cast<int>(
      std::max<size_t>(2, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      for (int lo = begin + w * grain; lo < end; lo += workers * grain) body(IndexRange{lo, std::min(end, lo + grain)});
    });
  for (auto& t : pool) t.join();
#else
  tbb::parallel_for(tbb::blocked_range<int>(begin, end, grain),
                    [&](const tbb::blocked_range<int>& r) { body(IndexRange{r.begin(), r.end()}); });
#endif
}

// A reduction with the same bits at any thread count: body(lo, hi) over the fixed chunks [c chunk,
// (c + 1) chunk) of [0, n) in parallel, joined in chunk order (TBB's own reduce splits by the schedule).
template <class T, class Body, class Join>
T orderedReduce(int n, int chunk, T identity, const Body& body, const Join& join) {
  const int chunks = n > 0 ? (n + chunk - 1) / chunk : 0;
  std::vector<T> part(chunks, identity);
  parallelFor(0, chunks, 1, [&](const IndexRange& r) {
    for (int c = r.begin(); c != r.end(); ++c) part[c] = body(c * chunk, std::min(n, (c + 1) * chunk));
  });
  T total = identity;
  for (const T& v : part) total = join(total, v);
  return total;
}

template <class Body>
double orderedSum(int n, int chunk, const Body& body) {
  return orderedReduce(n, chunk, 0.0, body, [](double a, double b) { return a + b; });
}

template <class Body>
double parallelMax(int n, int chunk, const Body& body) {  // max is exact in any order
  return orderedReduce(n, chunk, 0.0, body, [](double a, double b) { return std::max(a, b); });
}

}  // namespace thicket
