// The packing generator and the configuration readers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "engine/core/limits.h"
#include "engine/packing/packing_generator.h"
#include "engine/files/packing_io.h"
#include "engine/physics/neighbors.h"
#include "test_data.h"

using namespace thicket;
namespace fs = std::filesystem;

namespace {

PackingRequest request(int d, int n, double phi, std::uint64_t seed = 1) {
  PackingRequest q;
  q.dimension = d;
  q.n = n;
  q.phi = phi;
  q.seed = seed;
  return q;
}

std::string tempFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("thicket_test_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(Generator, DenseNonOverlappingAtTheLimits) {
  for (auto [d, n, phi] : {std::tuple{2, 2000, 0.80}, {3, 1000, 0.60}, {2, 50, 0.3}}) {
    const Packing p = generatePacking(request(d, n, phi));
    EXPECT_EQ(p.size(), n);
    EXPECT_NEAR(p.fraction(), phi, 1e-12);
    EXPECT_LE(largestOverlap(p), 0.0) << d << "D phi " << phi;
    for (const auto& x : p.position) {
      EXPECT_GE(x.x(), 0);
      EXPECT_LT(x.x(), p.box.lx);
      EXPECT_GE(x.z(), 0);
      EXPECT_LT(x.z(), p.box.lz);
      if (d == 2) {
        EXPECT_EQ(x.y(), 0.0);
      }
    }
  }
}

TEST(Generator, CompressesToThePapersDensities) {
  // above the direct limits (0.80, 0.60) the packing is compressed from there: every gap stays open
  for (auto [d, n, phi] : {std::tuple{2, 500, 0.83}, {3, 400, 0.63}}) {
    const Packing p = generatePacking(request(d, n, phi, 3));
    EXPECT_EQ(p.size(), n);
    EXPECT_NEAR(p.fraction(), phi, 1e-12);
    double smallestGap = 1e300;  // every pair, minimum image: the reduced gap 2r/(a_i + a_j) - 2
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        int z;
        const double r = p.box.separation(p.position[i], p.position[j], z).norm();
        smallestGap = std::min(smallestGap, 2 * r / (p.radius[i] + p.radius[j]) - 2);
      }
    EXPECT_GE(smallestGap, 1e-3) << d << "D phi " << phi;
    for (const auto& x : p.position) {
      EXPECT_GE(x.x(), 0);
      EXPECT_LT(x.x(), p.box.lx);
      EXPECT_GE(x.z(), 0);
      EXPECT_LT(x.z(), p.box.lz);
    }
    const Packing again = generatePacking(request(d, n, phi, 3));
    EXPECT_EQ(again.position, p.position);  // the same seed, the same packing
  }
  EXPECT_THROW(generatePacking(request(2, 100, 0.84)), InputError);
  EXPECT_THROW(generatePacking(request(3, 100, 0.64)), InputError);
}

TEST(Generator, EqualAreaOrVolumeFractionsByDefault) {
  EXPECT_EQ(largeCount(request(3, 200, 0.45)), 53);  // as LF_DEM's N = 200 packing: 147 small, 53 large
  EXPECT_EQ(largeCount(request(2, 500, 0.78)), 169);  // 500 / (1 + 1.96)
  PackingRequest q = request(2, 500, 0.78);
  q.numberMixing = true;
  q.numberFractionLarge = 0.3;
  EXPECT_EQ(largeCount(q), 150);
  const Packing p = generatePacking(q);
  EXPECT_EQ(std::count(p.radius.begin(), p.radius.end(), 1.4), 150);
}

TEST(Generator, ReproducibleFromItsSeed) {
  const Packing a = generatePacking(request(2, 300, 0.75, 9)), b = generatePacking(request(2, 300, 0.75, 9));
  const Packing c = generatePacking(request(2, 300, 0.75, 10));
  EXPECT_EQ(a.position, b.position);
  EXPECT_NE(a.position, c.position);
}

TEST(Generator, RefusesOutOfRange) {
  EXPECT_THROW(generatePacking(request(2, 100, 0.85)), InputError);
  EXPECT_THROW(generatePacking(request(3, 100, 0.65)), InputError);
  EXPECT_THROW(generatePacking(request(4, 100, 0.5)), InputError);
  EXPECT_THROW(generatePacking(request(2, 1, 0.5)), InputError);
  EXPECT_THROW(generatePacking(request(2, kMaxGeneratedParticles + 1, 0.5)), InputError);
}

TEST(PackingFiles, RoundTripBothFormats) {
  const Packing p = generatePacking(request(2, 100, 0.7));
  for (bool own : {false, true}) {
    const std::string path = tempFile(own ? "own.dat" : "lfdem.dat", "");
    if (own) writeThicketPacking(p, path); else writeLfdemPacking(p, path);
    const Packing q = readPacking(path);
    ASSERT_EQ(q.size(), p.size());
    EXPECT_EQ(q.dimension, 2);
    EXPECT_DOUBLE_EQ(q.box.lx, p.box.lx);
    for (int i = 0; i < p.size(); ++i) {
      EXPECT_DOUBLE_EQ(q.position[i].x(), p.position[i].x());
      EXPECT_DOUBLE_EQ(q.radius[i], p.radius[i]);
    }
  }
}

TEST(PackingFiles, ReadsLfdemRegressionPacking) {
  const Packing p = readPacking(fixture::dataDir() + "/lfdem_regression/D3N200VF0.45Bidi1.4_0.5Cubic_1.dat");
  EXPECT_EQ(p.size(), 200);
  EXPECT_EQ(p.dimension, 3);
  EXPECT_NEAR(p.fraction(), 0.45, 1e-4);
  EXPECT_EQ(std::count(p.radius.begin(), p.radius.end(), 1.4), 53);
}

TEST(PackingFiles, MalformedFilesNameTheLine) {
  const std::string head = "# np1 np2 vf lx ly lz vf1 vf2 disp\n# 2 0 0.1 20 0 20 0.1 0 0\n";
  auto message = [](const std::string& path) {
    try {
      readPacking(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(tempFile("bad1", head + "1 0 1 1\n2 0 x 1\n")).find(":4: 'x' is not a number"), std::string::npos);
  EXPECT_NE(message(tempFile("bad2", head + "1 0 1 1\n")).find("announces 2 particles"), std::string::npos);
  EXPECT_NE(message(tempFile("bad3", head + "1 0 1 1\n5 0 5 -1\n")).find(":4: the radius must be positive"),
            std::string::npos);
  EXPECT_NE(message(tempFile("bad4", head + "1 0 1 1\n50 0 5 1\n")).find(":4: the particle lies outside"),
            std::string::npos);
  EXPECT_NE(message(tempFile("bad5", "")).find("empty"), std::string::npos);
  EXPECT_NE(message(tempFile("bad6", "# a\n# 1 2\n")).find(":2: expected 9 header values"), std::string::npos);
  EXPECT_NE(message("/nonexistent/file.dat").find("cannot open"), std::string::npos);
}
