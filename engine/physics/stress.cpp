#include "engine/physics/stress.h"

#include <cmath>
#include <utility>

#include "engine/physics/forces.h"
#include "engine/physics/hydro.h"
#include "engine/core/parallel.h"
#include "kernels/stresslet.h"

namespace thicket {

// Pairs per partial stress sum. The partial sums are added in chunk order, so this number fixes the last bits
// of every stress (the regression scenes' stored numbers were made with it); it is not a tuning knob.
constexpr int kStressChunk = 1024;

namespace {

// The stresslets of listed pair k: S0 from the contact column (and the springs), S1 per unit rate.
// O = stresslet::Whole: the whole tensors; stresslet::ShearEntry: their x z entries alone (the same formulas).
template <class T>
struct PairStress {
  T S0, S1;
};

template <class O>
PairStress<typename O::T> pairStress(const PairSet& p, int k, const Box& box, const std::vector<Vec3>& x,
                                     const std::vector<double>& a, const Model& m, const ColumnVelocities& v) {
  const Mat3 E = unitShearStrain();
  const Vec3 w = unitShearVorticity();
  const int i = p.list.first[k], j = p.list.second[k];
  const Vec3& n = p.normal[k];
  PairStress<typename O::T> s{O::zero(), O::zero()};
  if (p.kind[k] == PairKind::kLubrication) {
    const auto& g = p.scalars[k];
    const auto f = p.factors[k];
    const bool tan = m.tangential();
    s.S0 = stresslet::velocityStresslet<O>(g, f, n, v.uC[i], v.wC[i], v.uC[j], v.wC[j], tan, m.rotationalYH);
    s.S1 = stresslet::strainStresslet<O>(g, f, n, E, tan) +
           stresslet::velocityStresslet<O>(g, f, n, v.uR[i], v.wR[i], v.uR[j], v.wR[j], tan, m.rotationalYH);
  } else if (p.kind[k] == PairKind::kContact) {
    // the dashpot, and an implicit spring (kernels/contact.h), which changes over the step by -K dt
    // (relative motion): the stress of the step is its time average, the springs at mid-step, so half
    const lub::ResistanceScalars d = pairResistance(p, k, a, m, 0.5);
    const double abar = 0.5 * (a[i] + a[j]);
    const Vec3 spring = -contact::normalSpringForce(m.kn, abar, p.gap[k]) * n + p.tangential[k];
    const Vec3 dash0 = contact::dashpotForceOnI(d, n, v.uC[i], v.wC[i], v.uC[j], v.wC[j]);
    const Vec3 uiT = v.uR[i] + unitAffineVelocity(x[i]);
    const Vec3 ujT = v.uR[j] + unitAffineVelocity(x[j]) + Vec3(p.zOffset[k] * box.lz, 0, 0);
    const Vec3 dash1 = contact::dashpotForceOnI(d, n, uiT, v.wR[i] + w, ujT, v.wR[j] + w);
    s.S0 = stresslet::contactStress<O>(p.rij[k], spring + dash0);
    s.S1 = stresslet::contactStress<O>(p.rij[k], dash1);
  }
  return s;
}

// Sums over fixed chunks of pairs in chunk order (the same bits at any thread count), by origin.
template <class O>
std::pair<PairStress<typename O::T>, PairStress<typename O::T>> sumByOrigin(
    const PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a, const Model& m,
    const ColumnVelocities& v) {
  using S = PairStress<typename O::T>;
  using Sums = std::pair<S, S>;  // hydrodynamic, contact
  const Sums none{{O::zero(), O::zero()}, {O::zero(), O::zero()}};
  return orderedReduce(p.size(), kStressChunk, none, [&](int lo, int hi) {
    Sums c = none;
    for (int k = lo; k < hi; ++k) {
      const S s = pairStress<O>(p, k, box, x, a, m, v);
      S& into = p.kind[k] == PairKind::kContact ? c.second : c.first;
      into.S0 += s.S0;
      into.S1 += s.S1;
    }
    return c;
  }, [](Sums u, const Sums& w) {
    u.first.S0 += w.first.S0;
    u.first.S1 += w.first.S1;
    u.second.S0 += w.second.S0;
    u.second.S1 += w.second.S1;
    return u;
  });
}

}  // namespace

StressSplit stressSplit(const PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                        const Model& m, const ColumnVelocities& v, double fraction, StressParts* parts, bool shearOnly) {
  const Mat3 E = unitShearStrain();
  StressSplit hydro, con;
  if (shearOnly) {  // one pass, the x z entries alone: all that the stress controller reads
    const auto [h, c] = sumByOrigin<stresslet::ShearEntry>(p, box, x, a, m, v);
    hydro.S0(0, 2) = hydro.S0(2, 0) = h.S0;
    hydro.S1(0, 2) = hydro.S1(2, 0) = h.S1;
    con.S0(0, 2) = con.S0(2, 0) = c.S0;
    con.S1(0, 2) = con.S1(2, 0) = c.S1;
  } else {  // one pass: each pair's stresslets go straight into its chunk's sums, in pair order
    const auto [h, c] = sumByOrigin<stresslet::Whole>(p, box, x, a, m, v);
    hydro = {h.S0, h.S1};
    con = {c.S0, c.S1};
  }
  const double V = box.volume();
  for (StressSplit* s : {&hydro, &con}) {
    s->S0 /= V;
    s->S1 /= V;
  }
  const double einstein = m.einstein ? 1.0 + 2.5 * fraction : 1.0;
  const Mat3 solvent = einstein * 2.0 * E / (6.0 * M_PI);  // 2 eta0 E with eta0 = 1/(6 pi)
  if (parts) *parts = StressParts{hydro, con, solvent};
  StressSplit total;
  total.S0 = hydro.S0 + con.S0;
  total.S1 = hydro.S1 + con.S1 + solvent;
  return total;
}

}  // namespace thicket
