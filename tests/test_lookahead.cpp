// The pair list built ahead (Dynamics::setLookahead, engine/physics/dynamics.h): the same trajectory as the list
// rebuilt in line, to round-off, and a state saved while a list is on its way (through checkpoint.h5)
// continues bit for bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "engine/run/loop_state.h"
#include "engine/physics/dynamics.h"
#include "fixtures.h"

using namespace thicket;

namespace {

constexpr double kSkin = 0.05;  // small, so that lists are rebuilt every few steps

Dynamics<3> squeezed(bool lookahead) {
  Dynamics<3> d(fixture::squeezedPacking(2, 300, 0.78, 0.985), Model{}, makeCholmodSolver(), kSkin);
  d.setLookahead(lookahead);
  return d;
}

// One Euler step at the stress 10 sigma0 with the adaptive step of docs/physics.md §4.7 (disp_max 1e-3).
void step(Dynamics<3>& d) {
  const Evaluation e = d.evaluate(FlowControl{true, 10.0 / (6 * M_PI), 0});
  ASSERT_TRUE(e.ok) << e.failure;
  d.advance(1e-3 / std::max({e.maxSpeed, e.maxSliding, std::abs(e.shearRate)}), e.shearRate);
}

double largestDifference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  return m;
}

}  // namespace

TEST(Lookahead, SwitchesToListsBuiltAheadAndFollowsTheInlineTrajectory) {
  Dynamics<3> ahead = squeezed(true), inline_ = squeezed(false);
  for (int k = 0; k < 120; ++k) {
    step(ahead);
    step(inline_);
  }
  EXPECT_GE(ahead.listsBuiltAhead(), 3) << "rebuilds " << ahead.rebuilds();
  EXPECT_EQ(inline_.listsBuiltAhead(), 0);
  EXPECT_GT(inline_.rebuilds(), 3);
  // the lists differ (built at other moments) and so does the round-off of the factor; nothing else
  EXPECT_LT(largestDifference(ahead.packing().position, inline_.packing().position), 1e-9);
  EXPECT_LT(largestDifference(ahead.velocity(), inline_.velocity()), 1e-7);
}

TEST(Lookahead, StateSavedWhileAListIsOnItsWayContinuesBitForBit) {
  Dynamics<3> a = squeezed(true);
  DynamicsState saved;
  for (int k = 0; k < 200 && saved.lookahead.steps == 0; ++k) {
    step(a);
    const DynamicsState s = a.saveState();
    if (s.lookahead.steps > 0 && s.lookahead.steps < Dynamics<3>::kLookaheadSteps) saved = s;  // mid-way
  }
  ASSERT_GT(saved.lookahead.steps, 0) << "no list was built ahead";
  ASSERT_EQ(saved.lookahead.x.size(), 300u);
  // through the checkpoint file
  const std::string path = testing::TempDir() + "/lookahead_" + std::to_string(getpid()) + ".h5";
  Checkpoint c;
  c.scene = "test";
  c.dyn = saved;
  writeCheckpoint(path, c);
  const Checkpoint back = readCheckpoint(path);
  std::remove(path.c_str());
  EXPECT_EQ(back.dyn.lookahead.steps, saved.lookahead.steps);
  EXPECT_EQ(back.dyn.lookahead.x, saved.lookahead.x);
  EXPECT_EQ(back.dyn.lookahead.drift, saved.lookahead.drift);
  EXPECT_EQ(back.dyn.lookahead.offset, saved.lookahead.offset);
  EXPECT_EQ(back.dyn.lookahead.strain, saved.lookahead.strain);
  Dynamics<3> b = squeezed(true);
  b.restoreState(back.dyn);
  const long aheadBefore = a.listsBuiltAhead();
  for (int k = 0; k < 40; ++k) {
    step(a);
    step(b);
  }
  EXPECT_GT(a.listsBuiltAhead(), aheadBefore) << "the list on its way was switched to";
  ASSERT_EQ(a.packing().position.size(), b.packing().position.size());
  for (std::size_t i = 0; i < a.packing().position.size(); ++i) {
    ASSERT_EQ(a.packing().position[i], b.packing().position[i]) << "particle " << i;
    ASSERT_EQ(a.velocity()[i], b.velocity()[i]) << "particle " << i;
  }
}
