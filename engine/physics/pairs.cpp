#include "engine/physics/pairs.h"
#include "engine/core/parallel.h"


#include <algorithm>

namespace thicket {

void installPairList(PairSet& p, PairList list, const std::vector<double>& a) {
  const int m = list.size();
  std::vector<int> state(m, contact::kNone), zoff(m, 0);
  std::vector<Vec3> stretch(m, Vec3::Zero()), normal(m, Vec3::UnitX());
  const bool rolling = !p.rollingStretch.empty();
  std::vector<Vec3> rollingStretch(rolling ? m : 0, Vec3::Zero());
  // Both lists are sorted by (first, second): merge to carry the history across the rebuild.
  for (int k = 0, o = 0; k < m && o < p.size();) {
    const auto newKey = std::make_pair(list.first[k], list.second[k]);
    const auto oldKey = std::make_pair(p.list.first[o], p.list.second[o]);
    if (newKey == oldKey) {
      state[k] = p.state[o];
      stretch[k] = p.stretch[o];
      if (rolling) rollingStretch[k] = p.rollingStretch[o];
      normal[k] = p.normal[o];
      zoff[k] = p.zOffset[o];
      ++k;
      ++o;
    } else if (newKey < oldKey) {
      ++k;
    } else {
      ++o;
    }
  }
  p.list = std::move(list);
  p.state = std::move(state);
  p.stretch = std::move(stretch);
  p.rollingStretch = std::move(rollingStretch);
  p.normal = std::move(normal);
  p.zOffset = std::move(zoff);
  p.scalars.resize(m);
  parallelFor(0, m, 512, [&](const IndexRange& r) {
    for (int k = r.begin(); k != r.end(); ++k)
      p.scalars[k] = lub::geometricScalars(a[p.list.first[k]], a[p.list.second[k]]);
  });
  p.rij.resize(m);
  p.gap.resize(m);
  p.kind.resize(m);
  p.factors.resize(m);
  p.resistance.resize(m);
  p.tangential.assign(m, Vec3::Zero());
  p.normalForce.assign(m, 0.0);
  p.contactForce.assign(m, Vec3::Zero());
}

namespace {

// The reduced-gap cutoff of lubrication (docs/physics.md §2.1): xi_max when 0.5 < a_i/a_j < 2, else the range
// a_i + a_j + xi_max min(a_i, a_j), i.e. xi_max min(a_i, a_j)/abar.
double lubricationCutoff(double ai, double aj, double maxGap) {
  const double ratio = ai / aj;
  if (ratio > 0.5 && ratio < 2.0) return maxGap;
  return maxGap * std::min(ai, aj) / (0.5 * (ai + aj));
}

// The repulsion of a pair at reduced gap xi: zero beyond LF_DEM's interaction range, the lubrication cutoff.
double repulsionInRange(const repulsion::Parameters& r, double ai, double aj, double xi, double cutoff) {
  return xi < cutoff ? repulsion::repulsiveForce(r, ai, aj, xi) : 0.0;
}

// The stretch of a contact before the law: zero for a new contact, else incremented with the motion over
// the old geometry (docs/physics.md §3.1, §3.3).
Vec3 stretchBeforeLaw(const PairSet& p, int k, int i, int j, const Vec3& oldNormal, int oldZOffset, bool wasContact,
                      const Box& box, const std::vector<double>& a, const PairMotion* motion) {
  if (!wasContact) return Vec3::Zero();
  Vec3 stretch = motion && motion->base ? (*motion->base)[k] : p.stretch[k];
  if (motion && motion->dt != 0.0) {
    const auto& U = *motion->U;
    const auto& W = *motion->W;
    const Vec3 ujImage = U[j] + Vec3(oldZOffset * motion->shearRate * box.lz, 0, 0);
    stretch += friction::slidingVelocity(oldNormal, a[i], a[j], U[i], W[i], ujImage, W[j]) * motion->dt;
  }
  return stretch;
}

// The rolling stretch before the law: zero for a new contact, else incremented with the rolling velocity over
// the old geometry (docs/physics.md §3.8).
Vec3 rollingBeforeLaw(const PairSet& p, int k, int i, int j, const Vec3& oldNormal, bool wasContact,
                      const std::vector<double>& a, const PairMotion* motion) {
  if (!wasContact) return Vec3::Zero();
  Vec3 stretch = p.rollingStretch[k];
  if (motion && motion->dt != 0.0)
    stretch += rolling::rollingVelocity(oldNormal, a[i], a[j], (*motion->W)[i], (*motion->W)[j]) * motion->dt;
  return stretch;
}

}  // namespace

void updatePairs(PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                 const Model& m, const PairMotion* motion) {
  const contact::Laws laws = m.contactLaws();
  const contact::DashpotCoefficients dash =
      contact::dashpotCoefficients(m.kn, m.relaxationTime, m.delta, m.tangential(), m.friction);
  const bool repel = laws.repulsion.on();
  if (repel) p.repulsion.resize(p.size());
  else p.repulsion.clear();
  const bool roll = m.friction && laws.rolling.on();
  for (auto* v : {&p.rollingStretch, &p.rolling}) v->resize(roll ? p.size() : 0, Vec3::Zero());
  p.rollingState.resize(roll ? p.size() : 0, rolling::kNotRolling);
  parallelFor(0, p.size(), 512, [&](const IndexRange& r) {
    for (int k = r.begin(); k != r.end(); ++k) {
      const int i = p.list.first[k], j = p.list.second[k];
      const Vec3 oldNormal = p.normal[k];
      const int oldZOffset = p.zOffset[k];
      const bool wasContact = p.state[k] != contact::kNone;
      const Vec3 d = box.separation(x[i], x[j], p.zOffset[k]);
      const double dist = d.norm();
      const double abar = 0.5 * (a[i] + a[j]);
      const double xi = dist / abar - 2.0;
      p.rij[k] = d;
      p.normal[k] = d / dist;
      p.gap[k] = xi;
      const double cutoff = lubricationCutoff(a[i], a[j], m.maxGap);
      if (repel) p.repulsion[k] = repulsionInRange(laws.repulsion, a[i], a[j], xi, cutoff);
      if (xi <= 0.0) {  // contact: the dashpot replaces lubrication (docs/physics.md §3.1, §3.6)
        p.kind[k] = PairKind::kContact;
        p.factors[k] = {0.0, 0.0};
        p.resistance[k] = lub::scaledResistance(p.scalars[k], dash.cn, dash.ct);
        if (dash.ct == 0.0) p.resistance[k] = lub::squeezeOnly(p.resistance[k]);
        const Vec3 stretch =
            m.friction ? stretchBeforeLaw(p, k, i, j, oldNormal, oldZOffset, wasContact, box, a, motion) : Vec3::Zero();
        const Vec3 rollingStretch = roll ? rollingBeforeLaw(p, k, i, j, oldNormal, wasContact, a, motion) : Vec3::Zero();
        const contact::Force f =
            contact::evaluateContact(laws, abar, xi, p.normal[k], stretch, p.state[k], rollingStretch);
        p.stretch[k] = f.stretch;
        p.tangential[k] = f.tangential;
        p.state[k] = f.state;
        p.normalForce[k] = f.normal;
        p.contactForce[k] = f.onI(p.normal[k]);
        if (roll) {
          p.rollingStretch[k] = f.rollingStretch;
          p.rolling[k] = f.rolling;
          p.rollingState[k] = f.rollingState;
        }
      } else {
        if (roll) {
          p.rollingStretch[k].setZero();
          p.rolling[k].setZero();
          p.rollingState[k] = rolling::kNotRolling;
        }
        p.state[k] = contact::kNone;
        p.stretch[k].setZero();
        p.tangential[k].setZero();
        p.normalForce[k] = 0.0;
        p.contactForce[k].setZero();
        if (xi < cutoff && m.lubrication != LubricationModel::kNone) {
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

void restoreContactForces(PairSet& p, const std::vector<double>& a, const Model& m) {
  const double kn = m.kn;
  p.repulsion.clear();
  if (m.repulsion.on()) {
    p.repulsion.resize(p.size());
    for (int k = 0; k < p.size(); ++k) {
      const double ai = a[p.list.first[k]], aj = a[p.list.second[k]];
      p.repulsion[k] = repulsionInRange(m.repulsion, ai, aj, p.gap[k], lubricationCutoff(ai, aj, m.maxGap));
    }
  }
  p.normalForce.assign(p.size(), 0.0);
  p.contactForce.assign(p.size(), Vec3::Zero());
  // the stored rolling stretch is the law's output: its force is kr abar times it where the rolling acts
  const contact::Laws laws = m.contactLaws();
  p.rolling.assign(p.rollingStretch.size(), Vec3::Zero());
  for (int k = 0; k < static_cast<int>(p.rolling.size()); ++k)
    if (p.kind[k] == PairKind::kContact && p.state[k] >= contact::kLocked)
      p.rolling[k] = laws.rolling.kr * 0.5 * (a[p.list.first[k]] + a[p.list.second[k]]) * p.rollingStretch[k];
  for (int k = 0; k < p.size(); ++k) {
    if (p.kind[k] != PairKind::kContact) continue;
    contact::Force f;
    f.normal = contact::normalSpringForce(kn, 0.5 * (a[p.list.first[k]] + a[p.list.second[k]]), p.gap[k]);
    f.tangential = p.tangential[k];
    p.normalForce[k] = f.normal;
    p.contactForce[k] = f.onI(p.normal[k]);
  }
}

double maxOverlap(const PairSet& p) {
  return parallelMax(p.size(), 2048, [&](int lo, int hi) {
    double m = 0;
    for (int k = lo; k < hi; ++k)
      if (p.kind[k] == PairKind::kContact) m = std::max(m, -p.gap[k]);
    return m;
  });
}

}  // namespace thicket
