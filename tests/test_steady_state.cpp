// Steady-state viscosity and its block-average error bar (analysis.md §3).
#include <gtest/gtest.h>

#include <random>

#include "engine/steady_state.h"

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
  const SteadyValue v = steadyViscosity(h, 0.0, true, 1.0);
  EXPECT_FALSE(v.ok);
  EXPECT_NE(v.note.find("window too short"), std::string::npos);
}
