// The CHOLMOD doorway: OpenMP regions run inline (engine/openmp_inline.h) give the same factor, bit for
// bit, as libgomp's, and an inline region runs its body once on the calling thread.
#include <gtest/gtest.h>

#include <thread>

#include "engine/dynamics.h"
#include "engine/openmp_inline.h"
#include "fixtures.h"

extern "C" void GOMP_parallel(void (*body)(void*), void* data, unsigned threads, unsigned flags);

using namespace thicket;

namespace {

struct RegionLog {
  int calls = 0;
  std::thread::id thread;
};

void recordRegion(void* data) {
  auto* log = static_cast<RegionLog*>(data);
  ++log->calls;
  log->thread = std::this_thread::get_id();
}

// Solution of R x = b for a squeezed 2D packing, with the regions inline or not.
std::vector<double> solveSqueezed(bool inlineRegions) {
  setOpenmpInline(inlineRegions);
  Dynamics<3> dyn(fixture::squeezedPacking(2, 400, 0.78, 0.985), Model{}, makeCholmodSolver(), 0.3);
  dyn.assemble();
  EXPECT_TRUE(dyn.factorize());
  std::vector<double> rhs(dyn.layout().pattern.n * 2), x;
  for (std::size_t k = 0; k < rhs.size(); ++k) rhs[k] = std::sin(0.37 * static_cast<double>(k));
  dyn.solve(rhs, x, 2);
  setOpenmpInline(false);
  return x;
}

}  // namespace

TEST(OpenmpInline, RegionRunsOnceOnTheCallingThread) {
  setOpenmpInline(true);
  RegionLog log;
  GOMP_parallel(recordRegion, &log, 4, 0);
  setOpenmpInline(false);
  EXPECT_EQ(log.calls, 1);
  EXPECT_EQ(log.thread, std::this_thread::get_id());
}

TEST(OpenmpInline, FactorIsBitIdenticalToLibgomps) {
  const std::vector<double> viaLibgomp = solveSqueezed(false);
  const std::vector<double> inlined = solveSqueezed(true);
  ASSERT_EQ(viaLibgomp.size(), inlined.size());
  ASSERT_GT(inlined.size(), 1000u);
  for (std::size_t k = 0; k < inlined.size(); ++k) ASSERT_EQ(inlined[k], viaLibgomp[k]) << "entry " << k;
}
