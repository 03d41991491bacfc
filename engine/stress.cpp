#include "engine/stress.h"

#include <cmath>

#include "engine/forces.h"
#include "engine/hydro.h"
#include "engine/parallel.h"
#include "kernels/stresslet.h"

namespace thicket {

namespace {

// The stresslets of listed pair k: S0 from the contact column (and the springs), S1 per unit rate.
StressSplit pairStress(const PairSet& p, int k, const Box& box, const std::vector<Vec3>& x,
                       const std::vector<double>& a, const Model& m, const ColumnVelocities& v) {
  const Mat3 E = unitShearStrain();
  const Vec3 w = unitShearVorticity();
  const int i = p.list.first[k], j = p.list.second[k];
  const Vec3& n = p.normal[k];
  StressSplit s;
  if (p.kind[k] == PairKind::kLubrication) {
    const auto& g = p.scalars[k];
    const auto f = p.factors[k];
    const bool tan = m.tangential();
    s.S0 = stresslet::velocityStresslet(g, f, n, v.uC[i], v.wC[i], v.uC[j], v.wC[j], tan, m.rotationalYH);
    s.S1 = stresslet::strainStresslet(g, f, n, E, tan) +
           stresslet::velocityStresslet(g, f, n, v.uR[i], v.wR[i], v.uR[j], v.wR[j], tan, m.rotationalYH);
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
    s.S0 = stresslet::contactStress(p.rij[k], spring + dash0);
    s.S1 = stresslet::contactStress(p.rij[k], dash1);
  }
  return s;
}

}  // namespace

StressSplit stressSplit(const PairSet& p, const Box& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                        const Model& m, const ColumnVelocities& v, double fraction, StressParts* parts) {
  const Mat3 E = unitShearStrain();
  struct ByOrigin {
    StressSplit hydro, con;
  };
  // one pass: each pair's stresslets go straight into its chunk's sums, in pair order
  const ByOrigin sum = orderedReduce(p.size(), 1024, ByOrigin{}, [&](int lo, int hi) {
    ByOrigin c;
    for (int k = lo; k < hi; ++k) {
      const StressSplit s = pairStress(p, k, box, x, a, m, v);
      StressSplit& into = p.kind[k] == PairKind::kContact ? c.con : c.hydro;
      into.S0 += s.S0;
      into.S1 += s.S1;
    }
    return c;
  }, [](ByOrigin u, const ByOrigin& v) {
    u.hydro.S0 += v.hydro.S0;
    u.hydro.S1 += v.hydro.S1;
    u.con.S0 += v.con.S0;
    u.con.S1 += v.con.S1;
    return u;
  });
  StressSplit hydro = sum.hydro, con = sum.con;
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
