#include "engine/pairs.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace thicket {

void installPairList(PairSet& p, PairList list, const std::vector<double>& a) {
  const int m = list.size();
  std::vector<int> state(m, contact::kNone);
  // Both lists are sorted by (first, second): merge to carry the history across the rebuild.
  for (int k = 0, o = 0; k < m && o < p.size();) {
    const auto newKey = std::make_pair(list.first[k], list.second[k]);
    const auto oldKey = std::make_pair(p.list.first[o], p.list.second[o]);
    if (newKey == oldKey) {
      state[k++] = p.state[o++];
    } else if (newKey < oldKey) {
      ++k;
    } else {
      ++o;
    }
  }
  p.list = std::move(list);
  p.state = std::move(state);
  p.scalars.resize(m);
  tbb::parallel_for(tbb::blocked_range<int>(0, m, 512), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k != r.end(); ++k)
      p.scalars[k] = lub::geometricScalars(a[p.list.first[k]], a[p.list.second[k]]);
  });
  p.rij.resize(m);
  p.normal.resize(m);
  p.gap.resize(m);
  p.zOffset.resize(m);
  p.kind.resize(m);
  p.factors.resize(m);
  p.resistance.resize(m);
}

void updatePairs(PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                 const Model& m) {
  const contact::DashpotCoefficients dash =
      contact::dashpotCoefficients(m.kn, m.relaxationTime, m.delta, m.tangential(), m.friction);
  tbb::parallel_for(tbb::blocked_range<int>(0, p.size(), 512), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k != r.end(); ++k) {
      const int i = p.list.first[k], j = p.list.second[k];
      const Vec3 d = box.separation(x[i], x[j], p.zOffset[k]);
      const double dist = d.norm();
      const double abar = 0.5 * (a[i] + a[j]);
      const double xi = dist / abar - 2.0;
      p.rij[k] = d;
      p.normal[k] = d / dist;
      p.gap[k] = xi;
      if (xi <= 0.0) {  // contact: the dashpot replaces lubrication (physics.md §3.1, §3.6)
        p.kind[k] = PairKind::kContact;
        if (p.state[k] == contact::kNone) p.state[k] = contact::kFrictionless;
        p.factors[k] = {0.0, 0.0};
        p.resistance[k] = lub::scaledResistance(p.scalars[k], dash.cn, dash.ct);
        if (dash.ct == 0.0) p.resistance[k] = lub::squeezeOnly(p.resistance[k]);
      } else {
        p.state[k] = contact::kNone;
        if (xi < m.maxGap && m.lubrication != LubricationModel::kNone) {
          p.kind[k] = PairKind::kLubrication;
          p.factors[k] = lub::gapFactors(xi, m.delta);
          p.resistance[k] = lub::scaledResistance(p.scalars[k], p.factors[k].fX, p.factors[k].fY);
          if (!m.tangential()) p.resistance[k] = lub::squeezeOnly(p.resistance[k]);
        } else {
          p.kind[k] = PairKind::kIdle;
          p.factors[k] = {0.0, 0.0};
          p.resistance[k] = lub::ResistanceScalars{};
        }
      }
    }
  });
}

double maxOverlap(const PairSet& p) {
  double m = 0.0;
  for (int k = 0; k < p.size(); ++k)
    if (p.kind[k] == PairKind::kContact) m = std::max(m, -p.gap[k]);
  return m;
}

}  // namespace thicket
