// Output schedules: by strain, by steps, log-spaced (engine/run/schedule.h).
#include <gtest/gtest.h>

#include <cmath>

#include "engine/run/schedule.h"

using namespace thicket;

TEST(Schedule, ByStrainLandsOnTheGrid) {
  Schedule s{Schedule::Kind::kStrain, 0.01, 0, 0};
  double next = s.first(0.5, 0);
  EXPECT_DOUBLE_EQ(next, 0.51);
  EXPECT_FALSE(s.due(next, 0.505, 3, 1e-9));
  EXPECT_TRUE(s.due(next, 0.51, 4, 1e-9));
  next = s.after(next, 0.5, 0.51, 4);
  EXPECT_NEAR(next, 0.52, 1e-12);
  EXPECT_EQ(s.landing(next), next);
}

TEST(Schedule, BySteps) {
  Schedule s{Schedule::Kind::kSteps, 0.01, 25, 0};
  double next = s.first(0.0, 0);
  EXPECT_FALSE(s.due(next, 1.0, 24, 1e-9));
  EXPECT_TRUE(s.due(next, 0.0, 25, 1e-9));
  EXPECT_EQ(s.after(next, 0.0, 0.3, 25), 50.0);
  EXPECT_TRUE(std::isinf(s.landing(next)));  // no step shortening
}

TEST(Schedule, LogSpaced) {
  Schedule s{Schedule::Kind::kLog, 0.001, 0, 4};
  double next = s.first(0.0, 0);
  EXPECT_DOUBLE_EQ(next, 0.001);
  int points = 1;
  while (next < 1.0 - 1e-9) {
    next = s.after(next, 0.0, next, 0);
    ++points;
  }
  EXPECT_EQ(points, 13);  // 0.001 .. 1: three decades at 4 per decade, plus the first
  EXPECT_NEAR(next, 1.0, 1e-9);
  // a record late by more than one interval skips to the next point above the strain
  EXPECT_GT(s.after(0.001, 0.0, 0.01, 0), 0.01);
}
