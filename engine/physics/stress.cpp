#include "engine/physics/stress.h"

#include <cmath>
#include <utility>

#include "engine/physics/forces.h"
#include "engine/physics/hydro.h"
#include "engine/core/dofs.h"
#include "engine/core/parallel.h"
#include "kernels/stresslet.h"

namespace thicket {

// Pairs per partial stress sum. The partial sums are added in chunk order, so this number fixes the last bits
// of every stress (the regression scenes' stored numbers were made with it); it is not a tuning knob.
constexpr int kStressChunk = 1024;

namespace {

// The repulsion's stresslet r (x) F_R of listed pair k (rate independent: an S0 alone; LF_DEM's XF term).
template <class O>
auto repulsionStress(const PairSet& p, int k) {
  return stresslet::contactStress<O>(p.rij[k], Vec3(-p.repulsion[k] * p.normal[k]));
}

// The stresslets of listed pair k, whole tensors: S0 from the contact column (and the springs), S1 per unit rate.
StressSplit pairStress(const PairSet& p, int k, const Box& box, const std::vector<Vec3>& x,
                       const std::vector<double>& a, const Model& m, const ColumnVelocities& v) {
  using O = stresslet::Whole;
  const Mat3 E = unitShearStrain();
  const Vec3 w = unitShearVorticity();
  const int i = p.list.first[k], j = p.list.second[k];
  const Vec3& n = p.normal[k];
  StressSplit s;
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
    const Vec3& spring = p.contactForce[k];
    const Vec3 dash0 = contact::dashpotForceOnI(d, n, v.uC[i], v.wC[i], v.uC[j], v.wC[j]);
    const Vec3 uiT = v.uR[i] + unitAffineVelocity(x[i]);
    const Vec3 ujT = v.uR[j] + unitAffineVelocity(x[j]) + Vec3(p.zOffset[k] * box.lz, 0, 0);
    const Vec3 dash1 = contact::dashpotForceOnI(d, n, uiT, v.wR[i] + w, ujT, v.wR[j] + w);
    s.S0 = stresslet::contactStress<O>(p.rij[k], spring + dash0);
    s.S1 = stresslet::contactStress<O>(p.rij[k], dash1);
  }
  return s;
}

// The pair sums by origin: lubrication, contacts, repulsion.
struct OriginSums {
  StressSplit hydro, contact, repulsion;
};

// Sums over fixed chunks of pairs in chunk order (the same bits at any thread count), by origin.
OriginSums sumByOrigin(const PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                       const Model& m, const ColumnVelocities& v) {
  const bool repel = !p.repulsion.empty();
  return orderedReduce(p.size(), kStressChunk, OriginSums{}, [&](int lo, int hi) {
    OriginSums c;
    for (int k = lo; k < hi; ++k) {
      const StressSplit s = pairStress(p, k, box, x, a, m, v);
      StressSplit& into = p.kind[k] == PairKind::kContact ? c.contact : c.hydro;
      into.S0 += s.S0;
      into.S1 += s.S1;
      if (repel && p.repulsion[k] != 0.0) c.repulsion.S0 += repulsionStress<stresslet::Whole>(p, k);
    }
    return c;
  }, [](OriginSums u, const OriginSums& w) {
    for (auto [into, from] : {std::pair{&u.hydro, &w.hydro}, {&u.contact, &w.contact}, {&u.repulsion, &w.repulsion}}) {
      into->S0 += from->S0;
      into->S1 += from->S1;
    }
    return u;
  });
}

// Per unit volume, with the solvent, the parts by origin and their total.
StressSplit totalStress(OriginSums o, const Box& box, const Model& m, double fraction, StressParts* parts) {
  const Mat3 E = unitShearStrain();
  const double V = box.volume();
  for (StressSplit* s : {&o.hydro, &o.contact, &o.repulsion}) {
    s->S0 /= V;
    s->S1 /= V;
  }
  const double einstein = m.einstein ? 1.0 + 2.5 * fraction : 1.0;
  const Mat3 solvent = einstein * 2.0 * E / (6.0 * M_PI);  // 2 eta0 E with eta0 = 1/(6 pi)
  if (parts) *parts = StressParts{o.hydro, o.contact, o.repulsion, solvent};
  StressSplit total;
  total.S0 = o.hydro.S0 + o.contact.S0 + o.repulsion.S0;
  total.S1 = o.hydro.S1 + o.contact.S1 + solvent;
  return total;
}

}  // namespace

StressSplit stressSplit(const PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                        const Model& m, const ColumnVelocities& v, double fraction, StressParts* parts) {
  // one pass: each pair's stresslets go straight into its chunk's sums, in pair order
  return totalStress(sumByOrigin(p, box, x, a, m, v), box, m, fraction, parts);
}

namespace {

// The coefficients of one pair's x z stresslet on (u_i, w_i, u_j, w_j), as a wrench (Fi, Ti, Fj, Tj): the
// x z entries of pairStress's formulas, differentiated. sym(s, v)_xz = v . sigma(s), sigma(s) = (s_z, 0, s_x)/2.
Vec3 shearDual(const Vec3& s) { return 0.5 * Vec3(s.z(), 0.0, s.x()); }

struct PairConstants {
  double hydro1 = 0, contact0 = 0, contact1 = 0, repulsion0 = 0;
};

PairConstants pairShearCoefficients(const PairSet& p, int k, const Box& box, const std::vector<Vec3>& x,
                                    const std::vector<double>& a, const Model& m, lub::PairWrench& g) {
  const int i = p.list.first[k], j = p.list.second[k];
  const Vec3& n = p.normal[k];
  PairConstants c;
  g = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  if (!p.repulsion.empty() && p.repulsion[k] != 0.0) c.repulsion0 = repulsionStress<stresslet::ShearEntry>(p, k);
  if (p.kind[k] == PairKind::kLubrication) {  // stresslet::velocityStresslet
    const auto& s = p.scalars[k];
    const auto f = p.factors[k];
    const bool tan = m.tangential();
    const double P = n.x() * n.z();
    const Vec3 sn = shearDual(n);
    g.Fi = -f.fX * (s.XG[0] + s.XG[2]) * P * n;
    g.Fj = -f.fX * (s.XG[1] + s.XG[3]) * P * n;
    if (tan) {
      const double* K = m.rotationalYH ? s.YH : s.YM;
      const Vec3 along = sn - P * n, turn = n.cross(sn);
      g.Fi -= 2 * f.fY * (s.YG[0] + s.YG[2]) * along;
      g.Fj -= 2 * f.fY * (s.YG[1] + s.YG[3]) * along;
      g.Ti = -2 * f.fY * (K[0] + K[2]) * turn;
      g.Tj = -2 * f.fY * (K[1] + K[3]) * turn;
    }
    c.hydro1 = stresslet::strainStresslet<stresslet::ShearEntry>(s, f, n, unitShearStrain(), tan);
  } else if (p.kind[k] == PairKind::kContact) {  // contact::dashpotForceOnI, its springs at mid-step
    const lub::ResistanceScalars d = pairResistance(p, k, a, m, 0.5);
    const Vec3 sr = shearDual(p.rij[k]);
    const double sn = sr.dot(n);
    const Vec3 across = sr - sn * n, turn = sr.cross(n);
    g.Fi = -(d.XA[0] * sn * n + d.YA[0] * across);
    g.Fj = -(d.XA[1] * sn * n + d.YA[1] * across);
    g.Ti = -d.YB[0] * turn;
    g.Tj = -d.YB[2] * turn;
    const Vec3& spring = p.contactForce[k];
    const Vec3 w = unitShearVorticity();
    const Vec3 uj = unitAffineVelocity(x[j]) + Vec3(p.zOffset[k] * box.lz, 0, 0);
    c.contact0 = stresslet::contactStress<stresslet::ShearEntry>(p.rij[k], spring);
    c.contact1 = stresslet::contactStress<stresslet::ShearEntry>(
        p.rij[k], contact::dashpotForceOnI(d, n, unitAffineVelocity(x[i]), w, uj, w));
  }
  return c;
}

}  // namespace

template <int D>
void buildShearFunctional(const PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                          const Model& m, ShearFunctional& f) {
  f.pairs.resize(p.size());
  const PairConstants c = orderedReduce(p.size(), kStressChunk, PairConstants{}, [&](int lo, int hi) {
    PairConstants s;
    for (int k = lo; k < hi; ++k) {
      const PairConstants ck = pairShearCoefficients(p, k, box, x, a, m, f.pairs.pair[k]);
      s.hydro1 += ck.hydro1;
      s.contact0 += ck.contact0;
      s.contact1 += ck.contact1;
      s.repulsion0 += ck.repulsion0;
    }
    return s;
  }, [](PairConstants u, const PairConstants& w) {
    u.hydro1 += w.hydro1;
    u.contact0 += w.contact0;
    u.contact1 += w.contact1;
    u.repulsion0 += w.repulsion0;
    return u;
  });
  f.hydro1 = c.hydro1;
  f.contact0 = c.contact0;
  f.contact1 = c.contact1;
  f.repulsion0 = c.repulsion0;
  const int n = static_cast<int>(x.size());
  f.hydro.resize(D * n);
  f.contact.resize(D * n);
  parallelFor(0, n, 512, [&](const IndexRange& r) {  // per particle, in its touch list's order, by origin
    for (int i = r.begin(); i != r.end(); ++i) {
      Vec3 gu[2] = {Vec3::Zero(), Vec3::Zero()}, gw[2] = {Vec3::Zero(), Vec3::Zero()};
      for (int t = p.list.touchStart[i]; t < p.list.touchStart[i + 1]; ++t) {
        const int k = p.list.touch[t];
        if (p.kind[k] == PairKind::kIdle) continue;  // no stresslet: its coefficients are zero
        const int o = p.kind[k] == PairKind::kContact;
        const lub::PairWrench& g = f.pairs.pair[k];
        const bool first = p.list.first[k] == i;
        gu[o] += first ? g.Fi : g.Fj;
        gw[o] += first ? g.Ti : g.Tj;
      }
      Dofs<D>::put(f.hydro.data() + D * i, gu[0], gw[0]);
      Dofs<D>::put(f.contact.data() + D * i, gu[1], gw[1]);
    }
  });
}

template void buildShearFunctional<3>(const PairSet&, const Box&, const std::vector<Vec3>&, const std::vector<double>&,
                                      const Model&, ShearFunctional&);
template void buildShearFunctional<6>(const PairSet&, const Box&, const std::vector<Vec3>&, const std::vector<double>&,
                                      const Model&, ShearFunctional&);

StressSplit shearStress(const ShearFunctional& f, const double* xC, const double* xR, int unknowns, const Box& box,
                        const Model& m, double fraction, StressParts* parts) {
  struct Dots {
    double hC = 0, hR = 0, cC = 0, cR = 0;
  };
  const Dots d = orderedReduce(unknowns, kStressChunk * 4, Dots{}, [&](int lo, int hi) {
    Dots s;
    for (int q = lo; q < hi; ++q) {
      s.hC += f.hydro[q] * xC[q];
      s.hR += f.hydro[q] * xR[q];
      s.cC += f.contact[q] * xC[q];
      s.cR += f.contact[q] * xR[q];
    }
    return s;
  }, [](Dots u, const Dots& w) {
    u.hC += w.hC;
    u.hR += w.hR;
    u.cC += w.cC;
    u.cR += w.cR;
    return u;
  });
  OriginSums o;
  o.hydro.S0(0, 2) = o.hydro.S0(2, 0) = d.hC;
  o.hydro.S1(0, 2) = o.hydro.S1(2, 0) = f.hydro1 + d.hR;
  o.contact.S0(0, 2) = o.contact.S0(2, 0) = f.contact0 + d.cC;
  o.contact.S1(0, 2) = o.contact.S1(2, 0) = f.contact1 + d.cR;
  o.repulsion.S0(0, 2) = o.repulsion.S0(2, 0) = f.repulsion0;
  return totalStress(o, box, m, fraction, parts);
}

}  // namespace thicket
