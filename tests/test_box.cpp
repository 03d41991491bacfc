// Lees-Edwards minimum image and wrapping against brute force over the sheared lattice (docs/physics.md §4.8).
#include <gtest/gtest.h>

#include <random>

#include "engine/core/box.h"

using namespace thicket;

namespace {

Vec3 bruteForceImage(const Box& b, const Vec3& xi, const Vec3& xj) {
  Vec3 best;
  double bestNorm = 1e300;
  const int ky = b.monolayer() ? 0 : 1;
  for (int kz = -1; kz <= 1; ++kz)
    for (int kx = -3; kx <= 3; ++kx)
      for (int y = -ky; y <= ky; ++y) {
        const Vec3 d = xj + Vec3(kx * b.lx + kz * b.offset, y * b.ly, kz * b.lz) - xi;
        if (d.norm() < bestNorm) {
          bestNorm = d.norm();
          best = d;
        }
      }
  return best;
}

}  // namespace

TEST(LeesEdwards, MinimumImageMatchesBruteForceForClosePairs) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (bool mono : {true, false}) {
    Box b{20.0, mono ? 0.0 : 18.0, 16.0, 0.0};
    for (int t = 0; t < 20000; ++t) {
      b.offset = u(rng) * b.lx;
      const Vec3 xi(u(rng) * b.lx, mono ? 0 : u(rng) * b.ly, u(rng) * b.lz);
      const Vec3 xj(u(rng) * b.lx, mono ? 0 : u(rng) * b.ly, u(rng) * b.lz);
      int z;
      const Vec3 d = b.separation(xi, xj, z);
      const Vec3 ref = bruteForceImage(b, xi, xj);
      // Pairs within the interaction range (< lz/2) have a unique nearest image: it must be found exactly.
      if (ref.norm() < 0.45 * std::min(b.lz, b.lx)) {
        EXPECT_LT((d - ref).norm(), 1e-9);
      }
      // Always a true image: d - (xj - xi) is a lattice vector of the sheared box.
      const Vec3 shift = d - (xj - xi);
      EXPECT_NEAR(shift.z(), z * b.lz, 1e-9);
      const double kx = (shift.x() - z * b.offset) / b.lx;
      EXPECT_NEAR(kx, std::round(kx), 1e-9);
    }
  }
}

TEST(LeesEdwards, WrapKeepsTheSameImage) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  Box b{20.0, 0.0, 16.0, 7.3};
  for (int t = 0; t < 10000; ++t) {
    Vec3 x(u(rng) * b.lx, 0, u(rng) * b.lz);  // at most one box outside in z
    const Vec3 before = x;
    b.wrap(x);
    EXPECT_GE(x.x(), 0);
    EXPECT_LT(x.x(), b.lx);
    EXPECT_GE(x.z(), 0);
    EXPECT_LT(x.z(), b.lz);
    // the wrapped point is the same particle: its separation from the original is zero in the minimum image
    int z;
    EXPECT_LT(b.separation(before, x, z).norm(), 1e-9);
  }
}

TEST(LeesEdwards, CrossingTheTopShiftsByTheOffset) {
  Box b{20.0, 0.0, 16.0, 5.0};
  Vec3 x(3.0, 0.0, 16.5);
  b.wrap(x);
  EXPECT_NEAR(x.z(), 0.5, 1e-12);
  EXPECT_NEAR(x.x(), 18.0, 1e-12);  // 3 - 5 + 20
  int z;
  const Vec3 d = b.separation(Vec3(3.0, 0.0, 15.9), Vec3(7.0, 0.0, 0.1), z);
  EXPECT_EQ(z, 1);  // j's image lies one box up, shifted by +offset
  EXPECT_NEAR(d.x(), 9.0, 1e-12);
  EXPECT_NEAR(d.z(), 0.2, 1e-12);
}

TEST(LeesEdwards, ShearKeepsOffsetInBox) {
  Box b{10.0, 0.0, 8.0, 9.0};
  b.shear(0.25);  // +2
  EXPECT_NEAR(b.offset, 1.0, 1e-12);
  b.shear(-0.5);
  EXPECT_NEAR(b.offset, 7.0, 1e-12);
}
