// The spatial renumbering of the particles (engine/packing/spatial_order.h): a permutation, neighbours in space
// close in memory, labels that lead back to the input order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/packing/packing_generator.h"
#include "engine/packing/spatial_order.h"

using namespace thicket;

namespace {

Packing generated(int d, int n, double phi) {
  PackingRequest q;
  q.dimension = d;
  q.n = n;
  q.phi = phi;
  q.seed = 4;
  return generatePacking(q);
}

// The mean distance between particles k and k + 1 (minimum image ignored: the box is large).
double meanStep(const Packing& p) {
  double s = 0;
  for (int k = 0; k + 1 < p.size(); ++k) s += (p.position[k + 1] - p.position[k]).norm();
  return s / (p.size() - 1);
}

}  // namespace

TEST(SpatialOrder, APermutationThatBringsNeighboursTogether) {
  for (int d : {2, 3}) {
    const Packing p = generated(d, d == 2 ? 1000 : 1500, d == 2 ? 0.7 : 0.5);
    const std::vector<int> order = spatialOrder(p);
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> identity(p.size());
    std::iota(identity.begin(), identity.end(), 0);
    ASSERT_EQ(sorted, identity) << d << "D";
    const Packing q = inSpatialOrder(p);
    // the generator's order is random: consecutive particles half a box apart; along the curve, a few radii
    EXPECT_GT(meanStep(p), 10.0) << d << "D";
    EXPECT_LT(meanStep(q), 0.25 * meanStep(p)) << d << "D";
    EXPECT_LT(meanStep(q), 6.0) << d << "D";
  }
}

TEST(SpatialOrder, LabelsLeadBackToTheInputOrder) {
  const Packing p = generated(2, 500, 0.7);
  const Packing q = inSpatialOrder(p);
  ASSERT_EQ(q.label.size(), 500u);
  EXPECT_EQ(inInputOrder(q, q.position), p.position);
  EXPECT_EQ(inInputOrder(q, q.radius), p.radius);
  for (int k = 0; k < q.size(); ++k) EXPECT_EQ(q.position[k], p.position[q.label[k]]);
  EXPECT_EQ(inInputOrder(p, p.radius), p.radius);  // no label: already the input order
  // a second renumbering composes with the first: the labels still name the input
  Packing shifted = q;
  std::reverse(shifted.position.begin(), shifted.position.end());
  std::reverse(shifted.radius.begin(), shifted.radius.end());
  std::reverse(shifted.label.begin(), shifted.label.end());
  const Packing r = inSpatialOrder(shifted);
  EXPECT_EQ(inInputOrder(r, r.position), p.position);
  EXPECT_EQ(r.position, q.position);  // the same curve, ties kept
}
