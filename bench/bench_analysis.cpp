// The analysis kernels: the (3,3) pebble game on a 2D contact network of N disks (the analysis asks for
// N = 5000 at every contact snapshot) and one collapse-fit landscape.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "engine/analysis/collapse_fit.h"
#include "engine/analysis/pebble_game.h"

namespace thicket {
namespace {

std::uint64_t mix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A triangular lattice of about n disks (periodic), each of its 3n bonds locked with probability pLocked,
// sliding with pSliding, else absent: a dense frictional network like a shear-thickened state.
std::vector<RigidContact> lattice(int side, double pLocked, double pSliding) {
  std::vector<RigidContact> c;
  std::uint64_t s = 7;
  auto id = [side](int x, int y) { return ((y + side) % side) * side + (x + side) % side; };
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      for (auto [dx, dy] : {std::pair{1, 0}, {0, 1}, {y % 2 ? 1 : -1, 1}}) {
        const double u = (mix(s) >> 11) * 0x1.0p-53;
        const int bonds = u < pLocked ? 2 : u < pLocked + pSliding ? 1 : 0;
        if (bonds) c.push_back({id(x, y), id(x + dx, y + dy), bonds});
      }
  return c;
}

void PebbleGame(benchmark::State& st) {
  const int side = static_cast<int>(st.range(0));
  const double pLocked = st.range(1) / 100.0;
  const std::vector<RigidContact> c = lattice(side, pLocked, 0.2);
  RigidityResult r;
  for (auto _ : st) {
    r = playPebbleGame(side * side, c);
    benchmark::DoNotOptimize(r.freePebbles);
  }
  st.counters["N"] = side * side;
  st.counters["s_max"] = r.sMax();
  st.counters["bonds"] = r.bonds;
}
// N = 5041 disks; 40 % locked (near rigidity percolation) and 70 % locked (a rigid network)
BENCHMARK(PebbleGame)->Args({71, 40})->Args({71, 70})->Unit(benchmark::kMillisecond);

void CollapseLandscape(benchmark::State& st) {
  std::vector<FitPoint> p;
  std::uint64_t s = 3;
  for (int k = 0; k < 60; ++k) p.push_back({3.0 * (mix(s) >> 11) * 0x1.0p-53, 2.5 * (mix(s) >> 11) * 0x1.0p-53, 0.02 * k});
  for (auto _ : st) benchmark::DoNotOptimize(lossLandscape(p, 0.2, 0.3, 0.22, 0.36, 101, 0.6, 4.48).loss.data());
}
BENCHMARK(CollapseLandscape)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace thicket
