// Resistance scalars against the table of docs/physics.md §2.3 (data file), the identities listed there, and
// the symmetry of every pair block.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <fstream>
#include <sstream>

#include "kernels/lubrication.h"
#include "test_data.h"

using namespace thicket;

namespace {

const double* coefficient(const lub::PairScalars& s, const std::string& name) {
  if (name == "XA") return s.XA;
  if (name == "YA") return s.YA;
  if (name == "YB") return s.YB;
  if (name == "YC") return s.YC;
  if (name == "XG") return s.XG;
  if (name == "YG") return s.YG;
  if (name == "YH") return s.YH;
  if (name == "XM") return s.XM;
  if (name == "YM") return s.YM;
  return nullptr;
}

}  // namespace

TEST(Lubrication, TableOfPhysicsMd) {
  std::ifstream in(fixture::dataDir() + "/resistance_table.csv");
  ASSERT_TRUE(in) << "missing resistance_table.csv";
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    double ai, aj, c[4];
    std::string name;
    row >> ai >> aj >> name >> c[0] >> c[1] >> c[2] >> c[3];
    const lub::PairScalars scalars = lub::geometricScalars(ai, aj);
    const double* got = coefficient(scalars, name);
    ASSERT_NE(got, nullptr) << name;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(got[k], c[k], 1e-6) << name << " (" << ai << "," << aj << ") entry " << k;
    ++rows;
  }
  EXPECT_EQ(rows, 27);
}

TEST(Lubrication, Identities) {
  for (auto [ai, aj] : {std::pair{1.0, 1.0}, {1.0, 1.4}, {1.4, 1.0}, {1.4, 1.4}, {1.0, 1.9}}) {
    const auto s = lub::geometricScalars(ai, aj);
    EXPECT_NEAR(s.XA[0], s.XA[3], 1e-14);
    EXPECT_NEAR(s.XA[0], -s.XA[1], 1e-14);
    EXPECT_NEAR(s.XA[1], s.XA[2], 1e-14);
    EXPECT_NEAR(s.YA[0], s.YA[3], 1e-14);
    EXPECT_NEAR(s.YA[0], -s.YA[1], 1e-14);
    EXPECT_NEAR(s.YB[1], -s.YB[0], 1e-14);
    EXPECT_NEAR(s.YB[3], -s.YB[2], 1e-14);
  }
}

// Storing the pair as (j, i) swaps the indices 1 <-> 2; the B coefficients also change sign, because the
// normal flips and B enters as YB N.
TEST(Lubrication, SwappingThePairSwapsTheIndices) {
  const auto a = lub::geometricScalars(1.0, 1.4), b = lub::geometricScalars(1.4, 1.0);
  for (int k = 0; k < 4; ++k) {
    const int swapped = 3 - k;  // 11 <-> 22, 12 <-> 21
    EXPECT_NEAR(a.XA[k], b.XA[swapped], 1e-14);
    EXPECT_NEAR(a.YA[k], b.YA[swapped], 1e-14);
    EXPECT_NEAR(a.YC[k], b.YC[swapped], 1e-14);
    EXPECT_NEAR(a.XM[k], b.XM[swapped], 1e-14);
    EXPECT_NEAR(a.YB[k], -b.YB[swapped], 1e-14);
  }
}

TEST(Lubrication, GapFactorsRegularised) {
  const auto f = lub::gapFactors(0.0, 1e-3);
  EXPECT_DOUBLE_EQ(f.fX, 1000.0);
  EXPECT_NEAR(f.fY, std::log(1000.0), 1e-12);
  EXPECT_EQ(lub::gapFactors(2.0, 0.0).fY, 0.0);  // f_X < 1: no log term
}

// The 12x12 block assembled from the four sub-blocks is symmetric, and positive semi-definite (a pair
// resists relative motion only), for random normals and both radii orders.
TEST(Lubrication, PairBlockSymmetricAndSemiDefinite) {
  std::srand(7);
  for (int trial = 0; trial < 50; ++trial) {
    Vec3 n = Vec3::Random().normalized();
    const double ai = trial % 2 ? 1.0 : 1.4, aj = trial % 3 ? 1.4 : 1.0;
    const auto g = lub::geometricScalars(ai, aj);
    const auto f = lub::gapFactors(0.01 + 0.4 * (trial % 7) / 7.0, 1e-3);
    const auto r = lub::scaledResistance(g, f.fX, f.fY);
    Eigen::Matrix<double, 12, 12> B;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) B.block<6, 6>(6 * a, 6 * b) = lub::subBlock6(r, n, a, b);
    EXPECT_LT((B - B.transpose()).cwiseAbs().maxCoeff(), 1e-12 * B.cwiseAbs().maxCoeff());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> es(B);
    EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9 * es.eigenvalues().maxCoeff());
  }
}

// The in-plane 3x3 block is the (u_x, u_z, omega_y) part of the 6x6 block when n_y = 0 (docs/physics.md §2.8),
// and the in-plane and out-of-plane unknowns do not couple.
TEST(Lubrication, MonolayerBlockIsTheInPlanePart) {
  const int in[3] = {0, 2, 4}, out[3] = {1, 3, 5};
  for (double angle : {0.0, 0.3, 1.1, 2.5, 4.0}) {
    const Vec3 n(std::cos(angle), 0.0, std::sin(angle));
    const auto g = lub::geometricScalars(1.0, 1.4);
    const auto f = lub::gapFactors(0.05, 1e-3);
    const auto r = lub::scaledResistance(g, f.fX, f.fY);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) {
        const auto b6 = lub::subBlock6(r, n, a, b);
        const auto b3 = lub::subBlock3(r, n, a, b);
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) {
            EXPECT_NEAR(b3(p, q), b6(in[p], in[q]), 1e-13);
            EXPECT_EQ(b6(in[p], out[q]), 0.0);
          }
      }
  }
}

// Equal spheres: the strain force equals the squeeze force of the affine approach velocity (docs/physics.md §2.6).
TEST(Lubrication, StrainForceEqualsSqueezeOfAffineMotion) {
  const Vec3 n = Vec3(1.0, 0.0, 1.0).normalized();
  const double xi = 0.05;
  const auto g = lub::geometricScalars(1.0, 1.0);
  const auto f = lub::gapFactors(xi, 1e-3);
  const auto w = lub::strainWrench(g, f, n, unitShearStrain(), false);
  const double enn = n.dot(unitShearStrain() * n);
  // the squeeze force XA11 f_X (relative normal velocity r enn), with r = 2 (the leading-order term)
  EXPECT_NEAR(w.Fi.dot(n), g.XA[0] * f.fX * 2.0 * enn, 1e-12);
  EXPECT_NEAR((w.Fi + w.Fj).norm(), 0.0, 1e-12);
}
