// Steady-state viscosity and its block-average error bar (docs/analysis.md §3).
#include <gtest/gtest.h>

#include <random>

#include "engine/analysis/steady_state.h"

using namespace thicket;

TEST(SteadyState, TimeAveragedRateUnderStressControl) {
  History h;
  double t = 0;
  for (int k = 0; k <= 1000; ++k) {  // strain 0..10 at a rate alternating 1 and 3
    h.strain.push_back(0.01 * k);
    h.time.push_back(t);
    t += 0.01 / ((k / 10) % 2 ? 3.0 : 1.0);
    h.viscosity.push_back(0);
    h.shearRate.push_back(0);
  }
  const SteadyValue v = steadyViscosity(h, 1.0, true, 6.0);
  ASSERT_TRUE(v.ok);
  // the time average of the rate is d(strain)/d(time) = 1.5, not the strain-weighted mean 2
  const double rate = (h.strain.back() - h.strain[100]) / (h.time.back() - h.time[100]);
  EXPECT_NEAR(v.value, 6.0 / rate, 1e-12);
  EXPECT_NEAR(rate, 1.5, 0.01);
  EXPECT_EQ(v.blocks, 18);
}

TEST(SteadyState, ErrorBarOfIndependentBlocks) {
  // white noise sampled densely: the block error bar approaches sigma / sqrt(samples)
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(50.0, 5.0);
  History h;
  for (int k = 0; k <= 200000; ++k) {
    h.strain.push_back(0.001 * k);
    h.time.push_back(0.001 * k);
    h.viscosity.push_back(g(rng));
    h.shearRate.push_back(1);
  }
  const SteadyValue v = steadyViscosity(h, 0.0, false, 0.0, 2.0);
  ASSERT_TRUE(v.ok);
  EXPECT_NEAR(v.value, 50.0, 0.1);
  const double expected = 5.0 / std::sqrt(200000.0);
  EXPECT_GT(v.error, 0.6 * expected);
  EXPECT_LT(v.error, 1.6 * expected);
}

TEST(SteadyState, ShortWindowSaysSo) {
  History h;
  for (int k = 0; k <= 150; ++k) {
    h.strain.push_back(0.01 * k);
    h.time.push_back(0.01 * k);
    h.viscosity.push_back(1);
    h.shearRate.push_back(1);
  }
  // 1.5 strain: three blocks of 0.5, so the mean and no error bar
  const SteadyValue v = steadyViscosity(h, 0.0, true, 1.0);
  ASSERT_TRUE(v.ok);
  EXPECT_FALSE(v.hasError);
  EXPECT_DOUBLE_EQ(v.value, 1.0);
  EXPECT_EQ(v.blocks, 3);
  EXPECT_NE(v.note.find("no error bar"), std::string::npos) << v.note;
  const SteadyValue z = steadyAverage(h, h.viscosity, 0.0);
  EXPECT_TRUE(z.ok && !z.hasError);
  // two records after the transient: a value; one: none
  const SteadyValue two = steadyViscosity(h, 1.49, true, 1.0);
  EXPECT_TRUE(two.ok && !two.hasError);
  EXPECT_DOUBLE_EQ(two.value, 1.0);
  const SteadyValue one = steadyViscosity(h, 1.5, true, 1.0);
  EXPECT_FALSE(one.ok);
  EXPECT_NE(one.note.find("window too short"), std::string::npos) << one.note;
}

// A correlated (AR(1)) series: the block error bar must include the correlation, i.e. match
// sigma * sqrt((1 + rho) / ((1 - rho) n)) rather than the naive sigma / sqrt(n).
TEST(SteadyState, ErrorBarOfACorrelatedSeries) {
  const double rho = 0.99, sigma = 4.0;  // correlation length about 100 samples = 0.1 strain
  const int n = 400000;
  std::vector<double> errors;
  for (std::uint64_t seed : {5u, 6u, 7u}) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, sigma * std::sqrt(1 - rho * rho));
    History h;
    double x = 0;
    for (int k = 0; k <= n; ++k) {
      x = rho * x + g(rng);
      h.strain.push_back(0.001 * k);
      h.time.push_back(0.001 * k);
      h.viscosity.push_back(100.0 + x);
      h.shearRate.push_back(1);
    }
    const SteadyValue v = steadyViscosity(h, 0.0, false, 0.0, 10.0);  // 40 blocks of 100 correlation lengths
    ASSERT_TRUE(v.ok);
    errors.push_back(v.error);
  }
  const double expected = sigma * std::sqrt((1 + rho) / ((1 - rho) * n));
  const double naive = sigma / std::sqrt(static_cast<double>(n));
  const double mean = (errors[0] + errors[1] + errors[2]) / 3;
  EXPECT_GT(mean, 0.7 * expected);
  EXPECT_LT(mean, 1.3 * expected);
  EXPECT_GT(mean, 5 * naive);  // the naive error bar would be 14x too small
}
